// Batches and sweeps on a Slurm cluster, through Slurm's own command-line tools as a user would use them
// (no Slurm library): an sbatch array script with one task per shard, each task `gso batch|sweep ...
// --shard $SLURM_ARRAY_TASK_ID/K`, and a `gso merge` job that waits for the array (afterany). A failed or
// preempted task is rerun by submitting its index again (`sbatch --array=I DIR/slurm/job.sh`): the shard
// resumes, and a second merge (`sbatch DIR/slurm/merge.sh`) writes the summaries.
#pragma once

#include <string>
#include <vector>

namespace gso::campaign {

struct SlurmOptions {
  std::string partition;                 // --partition (empty: the cluster's default)
  std::string time;                      // --time per task, e.g. 2:00:00 (empty: the partition's default)
  int cpus_per_task = 1;                 // --cpus-per-task, and each task's --jobs
  long long max_parallel = 0;            // at most this many tasks at once (--array=1-K%M); 0: no limit
  long long shards = 0;                  // array tasks; 0: one per cpus_per_task runs, at most 1000
  std::vector<std::string> sbatch_args;  // more #SBATCH lines, each one option such as --account=abc
  bool dry_run = false;                  // write the scripts and print the commands, submit nothing
};

struct SlurmJob {
  std::string name;                        // the job name's stem (the output directory's name)
  std::string out_dir;                     // absolute; the scripts and logs go to out_dir/slurm/
  std::vector<std::string> task_command;   // gso batch|sweep ... without --shard and --jobs, absolute paths
  std::vector<std::string> merge_command;  // gso merge DIR
  long long items = 0;                     // runs in all
};

struct SlurmSubmission {
  std::string job_script, merge_script;  // the files written
  long long shards = 0;
  std::vector<std::vector<std::string>> commands;  // the sbatch command lines, as run (or to run)
  std::string array_job_id, merge_job_id;          // empty in a dry run
};

// The checks that need no file: values, the shard count, and (unless a dry run) sbatch on PATH.
// Throws UserError naming the flag and value.
void validateSlurm(const SlurmOptions& options, long long items);

// The shard count for `items` runs.
long long slurmShards(const SlurmOptions& options, long long items);

// The array script and the merge script's text.
std::string slurmJobScript(const SlurmOptions& options, const SlurmJob& job);
std::string slurmMergeScript(const SlurmOptions& options, const SlurmJob& job);

// Writes out_dir/slurm/job.sh and merge.sh and, unless a dry run, submits them with `sbatch --parsable`.
// Throws UserError with sbatch's message when a submission fails.
SlurmSubmission submitToSlurm(const SlurmOptions& options, const SlurmJob& job);

}  // namespace gso::campaign
