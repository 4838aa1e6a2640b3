// How a batch names the directories of its runs: the batch runner, reproduce and the figures all find runs
// through this one function.
#pragma once

#include <string>

namespace gso::store {

// "run-007" for run `index` (0-based) of a batch of `runs`: zero-padded to 3 digits, or to the width of the
// last index past 1000 runs, so the names sort in run order.
std::string runDirName(long long index, long long runs);

}  // namespace gso::store
