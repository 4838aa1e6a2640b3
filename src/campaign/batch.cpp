#include "campaign/batch.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_digest.h"
#include "core/file_lock.h"
#include "core/progress.h"
#include "core/workers.h"
#include "run/run.h"
#include "run/scenes.h"
#include "scene/scene_params.h"
#include "store/json_file.h"
#include "store/run_dirs.h"
#include "store/stats.h"

namespace gso::campaign {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kSeedSource = "batch seed";
constexpr const char* kLockDir = ".locks";
constexpr const char* kSummaryFiles[] = {"summary.csv", "summary.json", "timing.json"};

// The metrics summarised over complete runs, as named in meta.json's "summary".
constexpr const char* kStatistics[] = {"mean_speed", "mean_abs_omega_z", "distance"};
constexpr const char* kCsvColumns[] = {"mean_speed", "std_speed", "mean_abs_omega_z", "distance"};

std::unique_ptr<Scene> loadRunScene(const BatchOptions& o, long long seed) {
  auto scene = run::openScene(o.scene_file, o.overrides);
  scene->table.applyValue("seed", std::to_string(seed), kSeedSource);
  return scene;
}

}  // namespace

std::string recordedScenePath(const std::string& file) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(file, ec), ec);
  return ec ? file : canonical.lexically_normal().string();
}

bool holdsFinishedRuns(const std::string& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().rfind("run-", 0) != 0) continue;
    if (fs::exists(it->path() / "meta.json", ec) || fs::exists(it->path() / "error.json", ec)) return true;
  }
  return false;
}

std::map<std::string, std::string> overrideValues(const std::string& scene_file,
                                                  const std::vector<std::string>& overrides) {
  const auto scene = run::openScene(scene_file, overrides);
  const json params = scene->table.toJson();
  std::map<std::string, std::string> values;
  for (const std::string& o : overrides) {
    std::string key = o.substr(0, o.find('='));
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    const json* node = store::findPath(params, key);
    values[key] = node ? node->dump() : std::string("null");
  }
  return values;
}

namespace {

// What makes a batch the same batch: the scene file by its canonical path, and the values the overrides
// give (so "a=1 b=2" and "b=2 a=1", or duration=300 and duration=5m, are one batch), runs and seed0. The
// overrides as typed are kept for the record.
json batchRecord(const BatchOptions& o) {
  return {{"format", "gso-batch-1"},  {"scene_file", recordedScenePath(o.scene_file)},
          {"overrides", o.overrides}, {"override_values", overrideValues(o.scene_file, o.overrides)},
          {"runs", o.runs},           {"seed0", o.seed0}};
}

// Refuses to mix two different batches in one directory; the params may differ (an edited scene file),
// which only reruns the affected runs. Returns the record on disk, or null when there is none (or when it
// differs but the directory holds no finished run, so there is nothing to protect).
json checkSameBatch(const fs::path& file, const json& wanted) {
  std::error_code ec;
  if (fs::symlink_status(file, ec).type() == fs::file_type::not_found) return json();
  if (!holdsFinishedRuns(file.parent_path().string())) return json();
  const std::optional<json> read = store::readJsonFileIfValid(file);  // a directory in its place is named
  if (!read) {
    throw UserError(
        fmt::format("'{}' is not a batch record (unreadable JSON); remove it or use another "
                    "output directory",
                    file.string()));
  }
  const json& old = *read;
  std::vector<std::string> diffs;
  // Records of an older gso have no override_values: their overrides are compared as typed.
  const char* overrides = old.contains("override_values") ? "override_values" : "overrides";
  for (const char* key : {"scene_file", overrides, "runs", "seed0"}) {
    const json before = old.contains(key) ? old[key] : json();
    if (before != wanted[key]) {
      diffs.push_back(fmt::format("{} was {}, now {}", key, before.dump(), wanted[key].dump()));
    }
  }
  if (!diffs.empty()) {
    throw UserError(
        fmt::format("'{}' holds a different batch ({}: {}); use another output directory or "
                    "remove it",
                    file.parent_path().string(), file.filename().string(), fmt::join(diffs, "; ")));
  }
  return old;
}

// More runs than this in one batch is a typo, and would only fill memory with the plan.
constexpr long long kMaxRuns = 1000000;

void checkOptions(const BatchOptions& o) {
  if (o.runs < 1) throw UserError(fmt::format("--runs must be at least 1, got {}", o.runs));
  if (o.runs > kMaxRuns) throw UserError(fmt::format("--runs must be at most {}, got {}", kMaxRuns, o.runs));
  if (o.scene_file.empty()) throw UserError("a batch needs a scene file");
  if (o.out_dir.empty()) throw UserError("a batch needs an output directory");
  if (o.seed0 >= 0 && o.runs - 1 > std::numeric_limits<long long>::max() - o.seed0) {
    throw UserError(fmt::format("seeds {} and {} more do not fit in a 64-bit seed", o.seed0, o.runs - 1));
  }
}

// A batch checked and ready to run: its options and the parameters of its first run (seed0).
struct Prepared {
  BatchOptions o;
  json params0;
};

// Every refusal happens here, before anything is written.
Prepared validate(const BatchOptions& o) {
  checkOptions(o);
  const auto first = run::openScene(o.scene_file, o.overrides);
  first->table.applyValue("seed", std::to_string(o.seed0 + o.runs - 1), kSeedSource);
  first->table.applyValue("seed", std::to_string(o.seed0), kSeedSource);
  if (fs::exists(fs::path(o.out_dir) / "batch.json"))
    checkSameBatch(fs::path(o.out_dir) / "batch.json", batchRecord(o));
  return {o, first->table.toJson()};
}

// Creates the directory and its record. batch.json is created exclusively when absent and replaced only when
// the parameters changed, so that shards starting together never write it twice.
void createDirectory(Prepared& p) {
  const fs::path dir(p.o.out_dir);
  ensureWritableDirectory(p.o.out_dir);
  ensureWritableDirectory((dir / kLockDir).string());
  const fs::path record_file = dir / "batch.json";
  json record = batchRecord(p.o);
  record["params"] = p.params0;
  const std::string text = record.dump(2) + "\n";
  if (createFileExclusively(record_file.string(), text)) return;
  const json old = checkSameBatch(record_file, batchRecord(p.o));
  if (old != record) writeFileAtomically(record_file.string(), text);
}

// Why a run whose meta.json says complete is not (its trace is not the one meta.json describes, or its summary
// is not the one it was written with), or "".
std::string traceProblem(const fs::path& run_dir, const json& meta) {
  if (!meta.value("summary_fnv1a64", json()).is_string() || !meta.value("summary", json()).is_object()) {
    return "its meta.json records no summary hash (written by an older gso)";
  }
  if (fnv1a64Of(meta["summary"].dump()) != meta["summary_fnv1a64"].get<std::string>()) {
    return "its meta.json's summary has another hash than it records (edited or damaged?)";
  }
  const json trace = meta.value("trace", json());
  if (!trace.is_object() || !trace.value("bytes", json()).is_number_unsigned() ||
      !trace.value("fnv1a64", json()).is_string()) {
    return "its meta.json records no trace size and hash (written by an older gso)";
  }
  std::error_code ec;
  const fs::path file = run_dir / "trace.csv";
  if (!fs::is_regular_file(file, ec)) return "its trace.csv is missing";
  if (fs::file_size(file, ec) != trace["bytes"].get<std::uint64_t>()) {
    return "its trace.csv has another size than its meta.json records (damaged?)";
  }
  if (digestFile(file.string()).fnv1a64 != trace["fnv1a64"].get<std::string>()) {
    return "its trace.csv has another hash than its meta.json records (damaged?)";
  }
  return "";
}

json paramsOfRun(const Prepared& p, long long index) {
  json params = p.params0;
  params["seed"] = p.o.seed0 + index;
  return params;
}

enum class Outcome { Kept, Complete, Failed, Busy };

struct RunReport {
  Outcome outcome = Outcome::Failed;
  std::string error;
  std::string note;  // why an existing complete run was redone
  double wall_time = 0.0;
};

// `before_running` is called (under no lock of ours) just before a run is actually run.
template <class F>
RunReport doRun(const Prepared& p, long long index, F&& before_running) {
  const BatchOptions& o = p.o;
  const std::string name = store::runDirName(index, o.runs);
  const fs::path dir = fs::path(o.out_dir) / name;
  const FileLock lock((fs::path(o.out_dir) / kLockDir / name).string());
  RunReport report;
  if (!lock.locked()) {
    report.outcome = Outcome::Busy;
    return report;
  }
  const auto scene = loadRunScene(o, o.seed0 + index);
  if (const std::optional<json> meta = store::readJsonFileIfValid(dir / "meta.json")) {
    if (meta->value("status", "") == "complete" && meta->contains("params")) {
      if ((*meta)["params"] != scene->table.toJson()) {
        report.note = "its meta.json has other parameters than this batch; running it again";
      } else if (const std::string problem = traceProblem(dir, *meta); !problem.empty()) {
        report.note = problem + "; running it again";
      } else {
        report.outcome = Outcome::Kept;
        return report;
      }
    }
  }
  before_running();
  // Whatever is left (a partial trace, *.tmp, an old error.json) belongs to an unfinished or stale run.
  fs::remove_all(dir);
  run::RunOptions ro;
  ro.out_dir = dir.string();
  const run::RunResult r = run::runScene(*scene, ro);
  report.outcome = r.ok ? Outcome::Complete : Outcome::Failed;
  report.error = r.error;
  report.wall_time = r.summary.wall_time;
  return report;
}

double number(const json& j, const char* key, const fs::path& file) {
  if (!j.contains(key) || !j[key].is_number()) {
    throw UserError(fmt::format("'{}' has no number '{}'", file.string(), key));
  }
  return j[key].get<double>();
}

// describe() sums in index order, so the digits do not depend on scheduling.
json statistics(const std::vector<double>& v) {
  const store::SampleStats s = store::describe(v);
  return {{"n", s.n}, {"mean", s.n > 0 ? json(s.mean) : json()}, {"std", s.n > 1 ? json(s.std) : json()}};
}

// What is on disk for each run of a batch.
struct RunState {
  enum { Complete, Failed, Missing } status = Missing;
  json file;           // meta.json or error.json
  std::string reason;  // why it is missing
};

std::vector<RunState> inspect(const Prepared& p) {
  std::vector<RunState> states(static_cast<size_t>(p.o.runs));
  for (long long i = 0; i < p.o.runs; ++i) {
    RunState& st = states[static_cast<size_t>(i)];
    const fs::path dir = fs::path(p.o.out_dir) / store::runDirName(i, p.o.runs);
    const json want = paramsOfRun(p, i);
    const std::optional<json> meta = store::readJsonFileIfValid(dir / "meta.json");
    if (meta && meta->value("status", "") == "complete") {
      if (meta->value("params", json()) != want) {
        st.reason = "its meta.json is from other parameters";
      } else if (const std::string problem = traceProblem(dir, *meta); !problem.empty()) {
        st.reason = problem;
      } else {
        st = {RunState::Complete, *meta, ""};
      }
      continue;
    }
    const std::optional<json> err = store::readJsonFileIfValid(dir / "error.json");
    if (err) {
      if (err->value("params", json()) == want) {
        st = {RunState::Failed, *err, ""};
      } else {
        st.reason = "its error.json is from other parameters";
      }
      continue;
    }
    st.reason = fs::exists(dir) ? "not finished (no meta.json or error.json)" : "not run";
  }
  return states;
}

std::vector<MissingRun> missingOf(const Prepared& p, const std::vector<RunState>& states) {
  std::vector<MissingRun> missing;
  for (long long i = 0; i < p.o.runs; ++i) {
    const RunState& st = states[static_cast<size_t>(i)];
    if (st.status == RunState::Missing) {
      missing.push_back({(fs::path(p.o.out_dir) / store::runDirName(i, p.o.runs)).string(), p.o.seed0 + i, st.reason});
    }
  }
  return missing;
}

// Writes the summaries from the run files on disk, so a resumed or merged batch is summarised exactly like
// one that ran through. Every run must be complete or failed.
BatchResult writeSummaries(const Prepared& p, const std::vector<RunState>& states,
                           std::optional<double> batch_wall_time) {
  const BatchOptions& o = p.o;
  BatchResult result;
  fmt::memory_buffer csv;
  auto out = std::back_inserter(csv);
  fmt::format_to(out, "run,seed,status,mean_speed,std_speed,mean_abs_omega_z,distance\n");
  json failures = json::array(), timing_runs = json::array();
  std::vector<double> values[std::size(kStatistics)];
  double run_wall_sum = 0.0;

  for (long long i = 0; i < o.runs; ++i) {
    const long long seed = o.seed0 + i;
    const fs::path dir = fs::path(o.out_dir) / store::runDirName(i, o.runs);
    const RunState& st = states[static_cast<size_t>(i)];
    GSO_CHECK(st.status != RunState::Missing, "summaries of a batch with missing runs");
    if (st.status == RunState::Complete) {
      const fs::path file = dir / "meta.json";
      const json& s = st.file.contains("summary") ? st.file["summary"] : json::object();
      fmt::format_to(out, "{},{},complete", i, seed);
      for (const char* key : kCsvColumns) fmt::format_to(out, ",{}", number(s, key, file));
      fmt::format_to(out, "\n");
      for (size_t k = 0; k < std::size(kStatistics); ++k) {
        values[k].push_back(number(s, kStatistics[k], file));
      }
      const double wall = number(st.file, "wall_time_s", file);
      timing_runs.push_back({{"run", i}, {"seed", seed}, {"wall_time_s", wall}});
      run_wall_sum += wall;
      ++result.complete;
      continue;
    }
    const std::string reason = st.file.value("error", std::string("diverged"));
    fmt::format_to(out, "{},{},failed,,,,\n", i, seed);
    failures.push_back({{"run", i}, {"seed", seed}, {"error", reason}});
    ++result.failed;
  }

  json summary = {{"format", "gso-batch-summary-2"},
                  {"scene_file", recordedScenePath(o.scene_file)},
                  {"overrides", o.overrides},
                  {"seed0", o.seed0},
                  {"runs", o.runs},
                  {"complete", result.complete},
                  {"failed", result.failed},
                  {"failures", failures}};
  json stats = json::object();
  for (size_t k = 0; k < std::size(kStatistics); ++k) stats[kStatistics[k]] = statistics(values[k]);
  summary["statistics"] = stats;
  // Everything that differs between two identical batches lives in timing.json, so the summaries compare
  // byte for byte whichever machines and shards ran them.
  json timing = {{"format", "gso-batch-timing-1"}, {"runs", timing_runs}, {"run_wall_time_sum_s", run_wall_sum}};
  if (batch_wall_time) timing["batch_wall_time_s"] = *batch_wall_time;

  const fs::path dir(o.out_dir);
  writeFileAtomically((dir / "summary.csv").string(), fmt::to_string(csv));
  writeFileAtomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  writeFileAtomically((dir / "timing.json").string(), timing.dump(2) + "\n");
  result.summarised = true;
  return result;
}

std::vector<BatchResult> runPrepared(std::vector<Prepared>& batches, int jobs_wanted, const Shard& shard, bool progress,
                                     const std::vector<std::string>& stale) {
  struct Item {
    size_t batch;
    long long index;
  };
  std::vector<Item> items;
  long long offset = 0;
  for (size_t b = 0; b < batches.size(); ++b) {
    for (long long i = 0; i < batches[b].o.runs; ++i) {
      if (shard.owns(offset + i)) items.push_back({b, i});
    }
    offset += batches[b].o.runs;
  }
  const long long total = static_cast<long long>(items.size());
  const bool bar_on = progress && ProgressBar::stderrIsTerminal();
  const bool lines_on = progress && !bar_on;
  ProgressBar bar(bar_on, static_cast<double>(total), "runs");
  std::mutex mu;  // guards everything below and stderr
  long long done = 0, failed_total = 0;
  std::vector<BatchResult> results(batches.size());
  std::vector<long long> ran(batches.size(), 0);
  std::vector<bool> stale_removed(batches.size(), false);
  bool global_stale_removed = false;

  // Summaries exist only for a finished batch: the first run actually run makes them stale.
  auto beforeRunning = [&](size_t b) {
    std::lock_guard<std::mutex> lock(mu);
    if (!stale_removed[b]) {
      for (const char* f : kSummaryFiles) removeOldFile((fs::path(batches[b].o.out_dir) / f).string());
      stale_removed[b] = true;
    }
    if (!global_stale_removed) {
      for (const std::string& f : stale) removeOldFile(f);
      global_stale_removed = true;
    }
  };
  auto one = [&](long long k) {
    const Item item = items[static_cast<size_t>(k)];
    const Prepared& p = batches[item.batch];
    const RunReport r = doRun(p, item.index, [&] { beforeRunning(item.batch); });
    std::lock_guard<std::mutex> lock(mu);
    std::string name = store::runDirName(item.index, p.o.runs);
    if (batches.size() > 1) name = fs::path(p.o.out_dir).filename().string() + "/" + name;
    if (!r.note.empty()) std::fprintf(stderr, "%s: %s\n", name.c_str(), r.note.c_str());
    ++done;
    BatchResult& res = results[item.batch];
    const long long seed = p.o.seed0 + item.index;
    switch (r.outcome) {
      case Outcome::Kept:
        ++res.skipped_existing;
        ++res.complete;
        break;
      case Outcome::Complete:
        ++res.complete;
        ++ran[item.batch];
        if (lines_on) {
          std::fprintf(stderr, "%s (seed %lld): complete in %.2f s [%lld/%lld]\n", name.c_str(), seed, r.wall_time,
                       done, total);
        }
        break;
      case Outcome::Failed:
        ++res.failed;
        ++failed_total;
        ++ran[item.batch];
        if (lines_on) {
          std::fprintf(stderr, "%s (seed %lld): failed: %s [%lld/%lld]\n", name.c_str(), seed, r.error.c_str(), done,
                       total);
        }
        break;
      case Outcome::Busy:
        ++res.busy;
        if (lines_on)
          std::fprintf(stderr, "%s (seed %lld): being run by another gso process; left to it\n", name.c_str(), seed);
        break;
    }
    bar.update(static_cast<double>(done), failed_total > 0 ? fmt::format("{} failed", failed_total) : "");
  };
  try {
    runOnWorkers(total, jobs_wanted, one);
  } catch (...) {
    // Nothing is removed here: another process may be running in the same directories. A record left
    // without runs is replaced by the next command (checkSameBatch), so a corrected command is not refused.
    bar.finish();
    throw;
  }
  bar.finish();
  long long kept = 0;
  for (const BatchResult& r : results) kept += r.skipped_existing;
  if (lines_on && kept > 0) std::fprintf(stderr, "kept %lld complete runs of an earlier batch\n", kept);
  return results;
}

}  // namespace

Shard parseShard(const std::string& text) {
  Shard s;
  const size_t slash = text.find('/');
  auto parse = [&](const std::string& part, long long& v) {
    if (part.empty() || part.size() > 18 || part.find_first_not_of("0123456789") != std::string::npos) return false;
    v = std::stoll(part);
    return true;
  };
  if (slash == std::string::npos || !parse(text.substr(0, slash), s.index) || !parse(text.substr(slash + 1), s.count) ||
      s.count < 1 || s.index < 1 || s.index > s.count) {
    throw UserError(fmt::format("--shard '{}': expected I/K with 1 <= I <= K (shard I of K), e.g. 2/4", text));
  }
  return s;
}

// The one check of --jobs: 0 is one worker per core.
static void checkJobs(int jobs) {
  if (jobs < 0) throw UserError(fmt::format("--jobs must be at least 0 (0: one per core), got {}", jobs));
}

void validateBatch(const BatchOptions& o) {
  checkJobs(o.jobs);
  validate(o);
}

std::vector<BatchResult> runBatches(const std::vector<BatchOptions>& options, int jobs, const Shard& shard,
                                    bool progress, const std::vector<std::string>& stale) {
  checkJobs(jobs);
  std::vector<Prepared> batches;
  for (const BatchOptions& o : options) batches.push_back(validate(o));
  for (Prepared& p : batches) createDirectory(p);
  return runPrepared(batches, jobs, shard, progress, stale);
}

BatchResult runBatch(const BatchOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  checkJobs(o.jobs);
  std::vector<Prepared> batches{validate(o)};
  createDirectory(batches[0]);
  BatchResult result = runPrepared(batches, o.jobs, o.shard, o.progress, {})[0];
  if (!o.shard.whole()) return result;
  // Runs another process held may be done by now; whatever is still missing is named.
  const std::vector<RunState> states = inspect(batches[0]);
  std::vector<MissingRun> missing = missingOf(batches[0], states);
  if (!missing.empty()) {
    if (result.busy > 0) return result;
    const std::string what = fmt::format("'{}': {} of {} runs are not done", o.out_dir, missing.size(), o.runs);
    throw IncompleteError(what, std::move(missing));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const BatchResult written = writeSummaries(batches[0], states, wall);
  result.complete = written.complete;
  result.failed = written.failed;
  result.summarised = true;
  return result;
}

BatchOptions readBatchRecord(const std::string& dir) {
  const fs::path file = fs::path(dir) / "batch.json";
  if (!fs::exists(file)) throw UserError("'" + dir + "' holds no batch (no batch.json)");
  const std::optional<json> j = store::readJsonFileIfValid(file);
  if (!j || j->value("format", "") != "gso-batch-1" || !(*j)["overrides"].is_array() ||
      !(*j)["runs"].is_number_integer() || !(*j)["seed0"].is_number_integer() || !(*j)["scene_file"].is_string() ||
      !(*j)["params"].is_object()) {
    throw UserError("'" + file.string() + "' is not a gso batch record");
  }
  BatchOptions o;
  o.scene_file = (*j)["scene_file"].get<std::string>();
  o.overrides = (*j)["overrides"].get<std::vector<std::string>>();
  o.runs = (*j)["runs"].get<long long>();
  o.seed0 = (*j)["seed0"].get<long long>();
  o.out_dir = dir;
  checkOptions(o);
  return o;
}

namespace {

Prepared preparedFromRecord(const BatchOptions& o) {
  const std::optional<json> j = store::readJsonFileIfValid(fs::path(o.out_dir) / "batch.json");
  GSO_CHECK(j.has_value(), "a batch record that readBatchRecord accepted");
  return {o, (*j)["params"]};
}

}  // namespace

std::vector<MissingRun> missingRuns(const BatchOptions& o) {
  const Prepared p = preparedFromRecord(o);
  return missingOf(p, inspect(p));
}

BatchResult mergeBatch(const BatchOptions& o) {
  const Prepared p = preparedFromRecord(o);
  const std::vector<RunState> states = inspect(p);
  std::vector<MissingRun> missing = missingOf(p, states);
  if (!missing.empty()) {
    const std::string what = fmt::format("'{}': {} of {} runs are not done", o.out_dir, missing.size(), o.runs);
    throw IncompleteError(what, std::move(missing));
  }
  return writeSummaries(p, states, std::nullopt);
}

}  // namespace gso::campaign
