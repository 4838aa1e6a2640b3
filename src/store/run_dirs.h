// How a batch names the directories of its runs and their locks: the batch runner, reproduce and the figures all
// find runs through these.
#pragma once

#include <string>

namespace gso::store {

// "run-007" for run `index` (0-based) of a batch of `runs`: zero-padded to 3 digits, or to the width of the
// last index past 1000 runs, so the names sort in run order.
std::string runDirName(long long index, long long runs);

// The directory of a batch's run locks (DIR/.locks), and the lock file of its run `name` (DIR/.locks/run-007): a
// run is locked while a process looks at it or runs it (core/file_lock.h).
inline constexpr const char* kLockDir = ".locks";
std::string runLockPath(const std::string& batch_dir, const std::string& run_name);
// The batch's own lock (DIR/.locks/batch): held shared by every process that runs the batch, alone by one that
// replaces its record.
std::string batchLockPath(const std::string& batch_dir);
// The sweep's own lock (DIR/.locks/sweep), held the same way by every process that runs the sweep.
std::string sweepLockPath(const std::string& sweep_dir);

}  // namespace gso::store
