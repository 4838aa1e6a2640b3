// A batch: one scene run with many seeds on a thread pool, each run in its own directory, and a summary
// table over all of them. Results depend only on (scene, overrides, seed), never on the number of threads,
// and rerunning the same command resumes an interrupted batch.
#pragma once

#include <string>
#include <vector>

namespace gso::experiment {

struct BatchOptions {
  std::string scene_file;
  std::vector<std::string> overrides;  // "key=value", applied in order after the scene file
  long long runs = 0;                  // run i (0-based) uses seed seed0 + i
  long long seed0 = 0;
  int jobs = 0;  // worker threads; 0 = std::thread::hardware_concurrency()
  std::string out_dir;
  bool progress = false;  // a progress line on a terminal, one line per finished run otherwise
};

struct BatchResult {
  long long complete = 0;          // complete runs in out_dir after the batch, kept ones included
  long long failed = 0;            // runs that diverged (each has an error.json)
  long long skipped_existing = 0;  // complete runs of an earlier invocation that were kept
};

// Runs out_dir/run-NNN/ for every seed (named by runDirName in run_dirs.h), then writes out_dir/summary.csv
// and out_dir/summary.json from the run files on disk. out_dir/batch.json records the scene file, overrides,
// runs and seed0; a batch into a directory whose batch.json differs in any of them is refused.
//
// Resuming: a run directory whose meta.json says "complete" with the same params this batch would use is
// kept; anything else (no meta.json, an error.json, or different params) is deleted and run again. Failed
// runs are rerun rather than kept because a run is deterministic: it fails the same way again, and keeping
// them would need a second rule for when a failure is stale.
//
// Throws UserError for bad options, scene or directory before any run starts; a UserError that only
// runScene detects (it depends on the robot and controller together) stops the batch after the runs in
// flight and is rethrown.
BatchResult runBatch(const BatchOptions& options);

}  // namespace gso::experiment
