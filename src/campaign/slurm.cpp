#include "campaign/slurm.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/names.h"
#include "core/process.h"
#include "core/quote.h"
#include "core/version.h"

namespace gso::campaign {

namespace {

namespace fs = std::filesystem;

bool onlyChars(const std::string& s, const std::string& allowed_extra) {
  for (char c : s) {
    const bool alnum = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
    if (!alnum && allowed_extra.find(c) == std::string::npos) return false;
  }
  return true;
}

std::string quoted(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + shellQuote(a);
  return s;
}

// The #SBATCH lines both scripts share: where the cluster runs them.
std::string commonHeader(const SlurmOptions& o) {
  std::string h;
  if (!o.partition.empty()) h += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) h += "#SBATCH --time=" + o.time + "\n";
  for (const std::string& a : o.sbatch_args) h += "#SBATCH " + a + "\n";
  return h;
}

std::string jobName(const SlurmJob& job) {
  std::string n = "gso-" + job.name;
  for (char& c : n) {
    if (!onlyChars(std::string(1, c), "._-")) c = '_';
  }
  return n;
}

// The job id from `sbatch --parsable`'s "id" or "id;cluster".
std::string submit(const std::vector<std::string>& argv) {
  const ProcessResult r = runProcess(argv);
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.exit_status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    std::string why = r.err.empty() ? r.out : r.err;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw UserError(fmt::format("--slurm: '{}' failed (exit {}): {}", quoted(argv), r.exit_status, why));
  }
  return id;
}

void writeScript(const std::string& path, const std::string& text) {
  writeFileAtomically(path, text);
  ::chmod(path.c_str(), 0755);
}

// A path that goes into a job script: no control character (a newline would end the #SBATCH block and
// start a shell command), and for #SBATCH --output no whitespace or '%' (sbatch's own syntax).
void checkScriptPath(const std::string& what, const std::string& path, bool in_sbatch_line) {
  if (hasControlCharacter(path)) {
    throw UserError(
        fmt::format("--slurm: {} {} holds a control character; Slurm scripts cannot carry it", what, quoteValue(path)));
  }
  for (const char c : path) {
    if (in_sbatch_line && (c == ' ' || c == '\t' || c == '%')) {
      throw UserError(
          fmt::format("--slurm: {} '{}' holds a space or '%', which an #SBATCH line cannot carry", what, path));
    }
  }
}

}  // namespace

long long slurmShards(const SlurmOptions& o, long long items) {
  if (o.shards > 0) return std::min(o.shards, items);
  const long long per_task = std::max(1, o.cpus_per_task);
  return std::min<long long>(1000, (items + per_task - 1) / per_task);
}

void validateSlurm(const SlurmOptions& o, long long items) {
  if (o.cpus_per_task < 1 || o.cpus_per_task > 4096) {
    throw UserError(fmt::format("--cpus-per-task must be 1 to 4096, got {}", o.cpus_per_task));
  }
  if (o.max_parallel < 0) throw UserError(fmt::format("--max-parallel must be at least 0, got {}", o.max_parallel));
  if (o.shards < 0) throw UserError(fmt::format("--shards must be at least 0 (0: automatic), got {}", o.shards));
  if (items < 1) throw UserError("--slurm: nothing to run");
  if (!o.partition.empty() && !onlyChars(o.partition, "_.,-")) {
    throw UserError(fmt::format("--partition '{}': letters, digits and '_', '.', ',', '-' only", o.partition));
  }
  if (!o.time.empty() && !onlyChars(o.time, ":-")) {
    throw UserError(fmt::format("--time '{}': a Slurm time such as 30, 2:00:00 or 1-12:00:00", o.time));
  }
  for (const std::string& a : o.sbatch_args) {
    if (a.size() < 2 || a[0] != '-' || a.find_first_of("\n\r") != std::string::npos) {
      throw UserError(fmt::format("--sbatch-arg '{}': one sbatch option on one line, such as --account=abc", a));
    }
  }
  if (!o.dry_run && findOnPath("sbatch").empty()) {
    throw UserError(
        "--slurm: sbatch not found on PATH (load the cluster's Slurm module, run on a login node, or pass "
        "--dry-run to write the scripts only)");
  }
}

std::string slurmJobScript(const SlurmOptions& o, const SlurmJob& job) {
  const long long k = slurmShards(o, job.items);
  std::string s = "#!/bin/bash\n";
  s += fmt::format("# Written by gso {} ({}): {} runs in {} array tasks, task I running shard I/{}.\n", kVersion,
                   kGitDescribe, job.items, k, k);
  s += "# Rerun a failed or preempted task I: sbatch --parsable --array=I job.sh, then\n";
  s += "# sbatch --dependency=afterany:<that job id> merge.sh (both in this directory).\n";
  s += "#SBATCH --job-name=" + jobName(job) + "\n";
  s += fmt::format("#SBATCH --array=1-{}{}\n", k, o.max_parallel > 0 ? fmt::format("%{}", o.max_parallel) : "");
  s += fmt::format("#SBATCH --cpus-per-task={}\n", o.cpus_per_task);
  s += "#SBATCH --output=" + job.out_dir + "/slurm/task-%a-%A.out\n";
  s += commonHeader(o);
  s += "set -eu\n";
  s += "exec " + quoted(job.task_command) + fmt::format(" --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\"", k) +
       fmt::format(" --jobs \"${{SLURM_CPUS_PER_TASK:-{}}}\"\n", o.cpus_per_task);
  return s;
}

std::string slurmMergeScript(const SlurmOptions& o, const SlurmJob& job) {
  std::string s = "#!/bin/bash\n";
  s += fmt::format("# Written by gso {} ({}): the summaries once every task of job.sh has ended.\n", kVersion,
                   kGitDescribe);
  s += "#SBATCH --job-name=" + jobName(job) + "-merge\n";
  s += "#SBATCH --cpus-per-task=1\n";
  s += "#SBATCH --output=" + job.out_dir + "/slurm/merge-%j.out\n";
  s += commonHeader(o);
  s += "set -eu\n";
  s += "exec " + quoted(job.merge_command) + "\n";
  return s;
}

SlurmSubmission submitToSlurm(const SlurmOptions& o, const SlurmJob& job) {
  validateSlurm(o, job.items);
  checkScriptPath("the output directory", job.out_dir, true);
  for (const std::string& a : job.task_command) checkScriptPath("the argument", a, false);
  for (const std::string& a : job.merge_command) checkScriptPath("the argument", a, false);
  const fs::path dir = fs::path(job.out_dir) / "slurm";
  ensureWritableDirectory(dir.string());
  SlurmSubmission sub;
  sub.shards = slurmShards(o, job.items);
  sub.job_script = (dir / "job.sh").string();
  sub.merge_script = (dir / "merge.sh").string();
  writeScript(sub.job_script, slurmJobScript(o, job));
  writeScript(sub.merge_script, slurmMergeScript(o, job));
  std::vector<std::string> array_cmd{"sbatch", "--parsable", sub.job_script};
  sub.commands.push_back(array_cmd);
  if (o.dry_run) {
    sub.commands.push_back({"sbatch", "--parsable", "--dependency=afterany:<job id>", sub.merge_script});
    return sub;
  }
  sub.array_job_id = submit(array_cmd);
  const std::string record = (dir / "submitted.txt").string();
  writeFileAtomically(record, fmt::format("array job {}\n", sub.array_job_id));
  std::vector<std::string> merge_cmd{"sbatch", "--parsable", "--dependency=afterany:" + sub.array_job_id,
                                     sub.merge_script};
  sub.commands.push_back(merge_cmd);
  try {
    sub.merge_job_id = submit(merge_cmd);
  } catch (const UserError& e) {
    throw UserError(
        fmt::format("{}; the array job {} was submitted: do not submit it again, but submit the merge "
                    "once it is accepted: sbatch --dependency=afterany:{} {}",
                    e.what(), sub.array_job_id, sub.array_job_id, shellQuote(sub.merge_script)));
  }
  writeFileAtomically(record, fmt::format("array job {}\nmerge job {}\n", sub.array_job_id, sub.merge_job_id));
  return sub;
}

}  // namespace gso::campaign
