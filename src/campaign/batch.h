// A batch: one scene run with many seeds on a thread pool, each run in its own directory, and a summary
// table over all of them. Results depend only on (scene, overrides, seed), never on the number of threads,
// processes or machines: a batch can be split into shards (--shard I/K) that run anywhere on a shared
// directory, and `gso merge` writes the same summaries as one machine running it through.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "run/scenes.h"

namespace gso::campaign {

// Shard I of K (1 <= I <= K) owns the items i with i mod K = I - 1: a fixed assignment, so shards never
// overlap, together cover every run, and any one of them can be rerun alone.
struct Shard {
  long long index = 1;
  long long count = 1;
  bool whole() const { return count == 1; }
  bool owns(long long item) const { return item % count == index - 1; }
};

// Parses "I/K"; throws UserError naming the flag and the text.
Shard parseShard(const std::string& text);

struct BatchOptions {
  std::string scene_file;
  std::vector<std::string> overrides;  // "key=value", applied in order after the scene file
  long long runs = 0;                  // run i (0-based) uses seed seed0 + i
  long long seed0 = 0;
  int jobs = 0;  // worker threads; 0 = std::thread::hardware_concurrency()
  std::string out_dir;
  bool progress = false;  // a progress line on a terminal, one line per finished run otherwise
  Shard shard;            // only runs this shard owns are run
  // The scene file as read once by whoever made these options (a sweep, for all its cells); when absent the
  // batch reads scene_file itself, once. Its file and overrides are scene_file's and overrides'.
  std::optional<run::SceneSource> source;
};

struct BatchResult {
  long long complete = 0;          // complete runs among those looked at, kept ones included
  long long failed = 0;            // runs that diverged (each has an error.json)
  long long skipped_existing = 0;  // complete runs of an earlier invocation that were kept
  long long busy = 0;              // runs another gso process held (locked) and was running: left to it
  bool summarised = false;         // summary.csv, summary.json and timing.json were written
};

// A batch or sweep that is not finished: the runs still missing, each with why.
struct MissingRun {
  std::string dir;  // the run directory
  long long seed = 0;
  std::string reason;
};
class IncompleteError : public UserError {
 public:
  IncompleteError(const std::string& what, std::vector<MissingRun> missing)
      : UserError(what), missing_(std::move(missing)) {}
  const std::vector<MissingRun>& missing() const { return missing_; }

 private:
  std::vector<MissingRun> missing_;
};

// Runs out_dir/run-NNN/ for every seed this shard owns (named by runDirName in run_dirs.h). A whole batch
// (no --shard) then writes out_dir/summary.csv and summary.json from the run files on disk (identical for
// identical batches) and timing.json (the wall times, which are not). out_dir/batch.json records the scene
// file, overrides, runs and seed0 (and the parameters of the first run); a batch into a directory whose
// batch.json differs in any of the first four is refused. batch.json is written only when it is absent or
// its parameters changed, so shards of one batch never rewrite it.
//
// Resuming: a run directory whose meta.json says "complete" with the same params this batch would use is
// kept; anything else (no meta.json, an error.json, or different params) is deleted and run again. Failed
// runs are rerun rather than kept because a run is deterministic: it fails the same way again, and keeping
// them would need a second rule for when a failure is stale. Each run is locked (out_dir/.locks/run-NNN)
// while it is looked at and run, so two processes on one directory never touch the same run: a run locked
// by another is left to it (BatchResult::busy), and its summaries to `gso merge`.
//
// Throws UserError for bad options, scene or directory before any run starts; a UserError that only
// runScene detects (it depends on the robot and controller together) stops the batch after the runs in
// flight and is rethrown.
BatchResult runBatch(const BatchOptions& options);

// The scene file as batch.json, sweep.json and the summaries record it: absolute and normalised, so that a
// batch started from one directory (or by Slurm with absolute paths) is the same batch from another.
std::string recordedScenePath(const std::string& file);

// Whether the batch directory holds a finished run (a run directory with meta.json or error.json): a record
// without one protects nothing, so a corrected command may replace it.
bool holdsFinishedRuns(const std::string& dir);

// The value each override gives its key in the scene's parameters (as JSON text), by key: two spellings of the
// same overrides, in any order, give the same map.
std::map<std::string, std::string> overrideValues(const nlohmann::json& params,
                                                  const std::vector<std::string>& overrides);

// The checks runBatch makes before it writes anything (options, scene, overrides, an existing batch.json);
// throws UserError.
void validateBatch(const BatchOptions& options);

// Several batches (the cells of a sweep) over one thread pool. Items are numbered across the batches in
// order (batch b's run i is item offset_b + i) and `shard` picks among them; each batch's own jobs and shard
// are ignored. Every batch is validated and its directory prepared before any run starts. `stale` files are
// removed before the first run that is actually run (a sweep's tables). Summaries are not written here.
std::vector<BatchResult> runBatches(const std::vector<BatchOptions>& batches, int jobs, const Shard& shard,
                                    bool progress, const std::vector<std::string>& stale = {});

// The batch recorded in dir/batch.json (scene file, overrides, runs, seed0; jobs and shard left at their
// defaults). Throws UserError when there is none or it is not a batch record.
BatchOptions readBatchRecord(const std::string& dir);

// The runs of a batch that are neither complete nor failed with the batch's parameters.
std::vector<MissingRun> missingRuns(const BatchOptions& batch);

// Writes the summaries of a batch whose runs are all done (complete or failed); throws IncompleteError
// listing the missing runs otherwise, and writes nothing.
BatchResult mergeBatch(const BatchOptions& batch);

}  // namespace gso::campaign
