// The one thread pool of gso's campaigns: a batch's runs (batch.cpp) and reproduce's filmed runs.
#pragma once

#include <functional>

namespace gso {

// Runs task(k) for k = 0 .. count - 1 on worker threads, each taking the next k until none is left. Workers: as
// `jobs` asks (0: the machine's cores), but never more than count, nor more than 4 per core (a run is CPU-bound,
// so more only costs memory: 2000 threads under a memory limit could not even start). Fewer threads than asked
// still finish the work (a line on stderr says so); none at all is a UserError. The first exception a task
// throws stops the others from taking more and is rethrown once every worker has returned.
void runOnWorkers(long long count, long long jobs, const std::function<void(long long)>& task);

}  // namespace gso
