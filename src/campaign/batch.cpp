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
#include "core/quote.h"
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
constexpr const char* kSummaryFiles[] = {"summary.csv", store::BatchSummary::kFile, "timing.json"};

// The scene of the batch's run with this seed.
std::unique_ptr<Scene> openRun(const run::SceneSource& source, long long seed) {
  auto scene = source.open();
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
    if (fs::exists(it->path() / store::RunRecord::kCompleteFile, ec) ||
        fs::exists(it->path() / store::RunRecord::kDivergedFile, ec)) {
      return true;
    }
  }
  return false;
}

std::map<std::string, std::string> overrideValues(const json& params, const std::vector<std::string>& overrides) {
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
store::BatchRecord batchRecord(const BatchOptions& o, const json& params0) {
  store::BatchRecord r;
  r.scene_file = recordedScenePath(o.scene_file);
  r.overrides = o.overrides;
  r.runs = o.runs;
  r.seed0 = o.seed0;
  r.params = params0;
  return r;
}

// The record in dir/batch.json, or nothing when there is none. Throws UserError naming the file (and the field)
// when it cannot be read as a batch record.
std::optional<store::BatchRecord> recordOnDisk(const fs::path& dir) {
  std::error_code ec;
  const fs::path file = dir / store::BatchRecord::kFile;
  if (fs::symlink_status(file, ec).type() == fs::file_type::not_found) return std::nullopt;
  const std::optional<json> read = store::readJsonFileIfValid(file);  // a directory in its place is named
  if (!read) {
    throw UserError(
        fmt::format("'{}' is not a batch record (unreadable JSON); remove it or use another "
                    "output directory",
                    file.string()));
  }
  try {
    return store::BatchRecord::fromJson(*read, file);
  } catch (const UserError& e) {
    throw UserError(fmt::format("{}; remove it or use another output directory", e.what()));
  }
}

// Refuses to mix two different batches in one directory; the params may differ (an edited scene file), which
// only reruns the affected runs. Returns the record on disk, or nothing when there is none (or when it differs
// but the directory holds no finished run, so there is nothing to protect).
std::optional<store::BatchRecord> checkSameBatch(const fs::path& dir, const store::BatchRecord& wanted) {
  std::error_code ec;
  if (fs::symlink_status(dir / store::BatchRecord::kFile, ec).type() == fs::file_type::not_found) return std::nullopt;
  if (!holdsFinishedRuns(dir.string())) return std::nullopt;
  const std::optional<store::BatchRecord> old = recordOnDisk(dir);
  const std::vector<std::string> diffs = old->differencesFrom(wanted);
  if (!diffs.empty()) {
    throw UserError(fmt::format("'{}' holds a different batch ({}: {}); use another output directory or remove it",
                                dir.string(), store::BatchRecord::kFile, fmt::join(diffs, "; ")));
  }
  return old;
}

void checkOptions(const BatchOptions& o) {
  if (o.runs < 1) throw UserError(fmt::format("--runs must be at least 1, got {}", o.runs));
  if (o.runs > store::kMaxRuns) {
    throw UserError(fmt::format("--runs must be at most {}, got {}", store::kMaxRuns, o.runs));
  }
  if (o.scene_file.empty()) throw UserError("a batch needs a scene file");
  if (o.out_dir.empty()) throw UserError("a batch needs an output directory");
  if (o.seed0 >= 0 && o.runs - 1 > std::numeric_limits<long long>::max() - o.seed0) {
    throw UserError(fmt::format("seeds {} and {} more do not fit in a 64-bit seed", o.seed0, o.runs - 1));
  }
}

// Refuses a directory whose place of a run (DIR/run-NNN) holds something else than a directory (a file, a link to
// one), before any run is run: the batch would stop there after the runs before it, or remove the file.
void checkRunPlaces(const BatchOptions& o) {
  const std::string first = store::runDirName(0, o.runs);
  std::error_code ec;
  for (fs::directory_iterator it(o.out_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() != first.size() || name.rfind("run-", 0) != 0 ||
        !std::all_of(name.begin() + 4, name.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        std::stoll(name.substr(4)) >= o.runs) {
      continue;
    }
    std::error_code type_ec;
    if (!fs::is_directory(it->path(), type_ec)) {
      throw UserError(
          fmt::format("{} is not a directory, and the batch's run {} goes there; remove it or use another "
                      "output directory",
                      quoteValue(it->path().string()), name));
    }
  }
}

// A batch checked and ready to run: its options, its scene (read once) and its record, which holds the
// parameters of its first run (seed0).
struct Prepared {
  BatchOptions o;
  run::SceneSource source;
  store::BatchRecord record;
  std::shared_ptr<FileLock> lock;  // the directory's batch lock, held shared while the batch runs
};

// Every refusal happens here, before anything is written.
Prepared validate(const BatchOptions& o) {
  checkOptions(o);
  Prepared p{o, o.source ? o.source->with({}) : run::SceneSource(o.scene_file, o.overrides), {}, nullptr};
  openRun(p.source, o.seed0 + o.runs - 1);
  p.record = batchRecord(o, openRun(p.source, o.seed0)->table.toJson());
  // The values the overrides give, before the batch sets the seed (a --set seed=7 is recorded as 7).
  p.record.override_values = overrideValues(p.source.open()->table.toJson(), o.overrides);
  checkSameBatch(fs::path(o.out_dir), p.record);
  checkRunPlaces(o);
  return p;
}

// Creates the directory and its record. batch.json is created exclusively when absent and replaced only when
// the parameters changed, so that shards starting together never write it twice.
void createDirectory(Prepared& p) {
  const fs::path dir(p.o.out_dir);
  ensureWritableDirectory(p.o.out_dir);
  ensureWritableDirectory((dir / store::kLockDir).string());
  // Every gso process working on the directory holds its batch lock shared, from before the record is made
  // until it is done; the record is replaced only under the lock held alone.
  p.lock = std::make_shared<FileLock>(store::batchLockPath(p.o.out_dir), FileLock::Mode::Shared);
  if (!p.lock->locked()) {
    throw UserError(fmt::format("'{}': another gso process is replacing its batch record; try again", p.o.out_dir));
  }
  const fs::path record_file = dir / store::BatchRecord::kFile;
  const std::string text = p.record.toJson().dump(2) + "\n";
  if (createFileExclusively(record_file.string(), text)) return;
  // Another batch whose runs the directory holds is refused; a record that protects no run may be replaced, even
  // one that cannot be read (a corrected command is not refused).
  std::optional<store::BatchRecord> old = checkSameBatch(dir, p.record);
  if (!old) {
    try {
      old = recordOnDisk(dir);
    } catch (const UserError&) {
    }
  }
  if (old && old->toJson() == p.record.toJson()) return;  // this batch, as another shard or an earlier run made it
  // Another record (this batch with edited parameters, or another batch that has no finished run yet): replaced
  // only when no other gso process works on the directory, so two batches started together never both run.
  if (!p.lock->change(FileLock::Mode::Exclusive)) {
    const std::vector<std::string> diffs = old ? old->differencesFrom(p.record) : std::vector<std::string>{};
    throw UserError(
        fmt::format("'{}' holds {} that another gso process is running{}; wait for it, or use another output directory",
                    p.o.out_dir,
                    !old            ? "a batch record"
                    : diffs.empty() ? "this batch with other parameters"
                                    : "a different batch",
                    diffs.empty() ? "" : fmt::format(" ({}: {})", store::BatchRecord::kFile, fmt::join(diffs, "; "))));
  }
  writeFileAtomically(record_file.string(), text);
  p.lock->change(FileLock::Mode::Shared);
}

json paramsOfRun(const Prepared& p, long long index) {
  json params = p.record.params;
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
  const FileLock lock(store::runLockPath(o.out_dir, name));
  RunReport report;
  if (!lock.locked()) {
    report.outcome = Outcome::Busy;
    return report;
  }
  const auto scene = openRun(p.source, o.seed0 + index);
  const store::RunCheck check = store::checkRun(dir, scene->table.toJson());
  if (check.state == store::RunCheck::State::Complete) {
    report.outcome = Outcome::Kept;
    return report;
  }
  if (check.had_complete_record) report.note = check.reason + "; running it again";
  before_running();
  run::RunOptions ro;
  ro.out_dir = dir.string();
  ro.lock = false;  // held above
  // A run killed after a checkpoint (output.checkpoint_every) continues from it; one whose checkpoint cannot be
  // opened (not this run's, or its trace not the one it recorded) is run again from the start, and the batch says
  // why. Only the opening falls back: an error of the continued run itself is the run's.
  std::error_code ec;
  std::unique_ptr<run::Session> session;
  if (!check.had_complete_record && fs::is_regular_file(dir / run::kCheckpointFile, ec)) {
    ro.resume = true;
    try {
      session = std::make_unique<run::Session>(*scene, ro, run::Driver::Scene);
      report.note = "continued from its checkpoint";
    } catch (const UserError& e) {
      report.note = std::string(e.what()) + "; running it again from the start";
    }
    ro.resume = false;
  }
  if (!session) {
    // Whatever is left (a partial trace, *.tmp, an old error.json) belongs to an unfinished or stale run.
    fs::remove_all(dir);
    session = std::make_unique<run::Session>(*scene, ro, run::Driver::Scene);
  }
  const run::RunResult r = run::runToEnd(*session, *scene, ro);
  report.outcome = r.ok ? Outcome::Complete : Outcome::Failed;
  report.error = r.error;
  report.wall_time = r.wall_time;
  return report;
}

// What is on disk for each run of a batch, by the one completeness check (store::checkRun).
std::vector<store::RunCheck> inspect(const Prepared& p) {
  std::vector<store::RunCheck> states;
  for (long long i = 0; i < p.o.runs; ++i) {
    states.push_back(store::checkRun(fs::path(p.o.out_dir) / store::runDirName(i, p.o.runs), paramsOfRun(p, i)));
  }
  return states;
}

std::vector<MissingRun> missingOf(const Prepared& p, const std::vector<store::RunCheck>& states) {
  std::vector<MissingRun> missing;
  for (long long i = 0; i < p.o.runs; ++i) {
    const store::RunCheck& st = states[static_cast<size_t>(i)];
    if (st.state == store::RunCheck::State::Missing) {
      missing.push_back({(fs::path(p.o.out_dir) / store::runDirName(i, p.o.runs)).string(), p.o.seed0 + i, st.reason});
    }
  }
  return missing;
}

// Writes the summaries from the run files on disk, so a resumed or merged batch is summarised exactly like
// one that ran through. Every run must be complete or failed.
BatchResult writeSummaries(const Prepared& p, const std::vector<store::RunCheck>& states,
                           std::optional<double> batch_wall_time) {
  const BatchOptions& o = p.o;
  BatchResult result;
  fmt::memory_buffer csv;
  auto out = std::back_inserter(csv);
  fmt::format_to(out, "run,seed,status");
  for (const store::Metric m : store::batchCsvMetrics()) fmt::format_to(out, ",{}", store::metricName(m));
  fmt::format_to(out, "\n");
  store::BatchSummary summary;
  summary.scene_file = recordedScenePath(o.scene_file);
  summary.overrides = o.overrides;
  summary.seed0 = o.seed0;
  summary.runs = o.runs;
  store::BatchTiming timing;
  timing.batch_wall_time_s = batch_wall_time;
  std::map<store::Metric, std::vector<double>> values;

  for (long long i = 0; i < o.runs; ++i) {
    const long long seed = o.seed0 + i;
    const store::RunCheck& st = states[static_cast<size_t>(i)];
    GSO_CHECK(st.state != store::RunCheck::State::Missing && st.record, "summaries of a batch with missing runs");
    const store::RunRecord& record = *st.record;
    if (st.state == store::RunCheck::State::Complete) {
      fmt::format_to(out, "{},{},complete", i, seed);
      for (const store::Metric m : store::batchCsvMetrics()) fmt::format_to(out, ",{}", record.summary.value(m));
      fmt::format_to(out, "\n");
      for (const store::Metric m : store::batchStatisticMetrics()) values[m].push_back(record.summary.value(m));
      timing.runs.push_back({i, seed, record.wall_time_s});
      timing.run_wall_time_sum_s += record.wall_time_s;
      ++result.complete;
      continue;
    }
    fmt::format_to(out, "{},{},failed{}\n", i, seed, std::string(store::batchCsvMetrics().size(), ','));
    summary.failures.push_back({i, seed, record.error.empty() ? "diverged" : record.error});
    ++result.failed;
  }
  summary.complete = result.complete;
  summary.failed = result.failed;
  for (const store::Metric m : store::batchStatisticMetrics()) summary.statistics[m] = store::Statistic::of(values[m]);

  // Everything that differs between two identical batches lives in timing.json, so the summaries compare
  // byte for byte whichever machines and shards ran them.
  const fs::path dir(o.out_dir);
  writeFileAtomically((dir / "summary.csv").string(), fmt::to_string(csv));
  writeFileAtomically((dir / store::BatchSummary::kFile).string(), summary.toJson().dump(2) + "\n");
  writeFileAtomically((dir / "timing.json").string(), timing.toJson().dump(2) + "\n");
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
  const std::vector<store::RunCheck> states = inspect(batches[0]);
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
  const store::BatchRecord r = store::BatchRecord::read(dir);
  BatchOptions o;
  o.scene_file = r.scene_file;
  o.overrides = r.overrides;
  o.runs = r.runs;
  o.seed0 = r.seed0;
  o.out_dir = dir;
  checkOptions(o);
  return o;
}

namespace {

// A recorded batch, for its summaries: no scene is opened, so a batch merges after its scene file is gone.
Prepared preparedFromRecord(const BatchOptions& o) { return {o, {}, store::BatchRecord::read(o.out_dir), nullptr}; }

}  // namespace

std::vector<MissingRun> missingRuns(const BatchOptions& o) {
  const Prepared p = preparedFromRecord(o);
  return missingOf(p, inspect(p));
}

BatchResult mergeBatch(const BatchOptions& o) {
  const Prepared p = preparedFromRecord(o);
  const std::vector<store::RunCheck> states = inspect(p);
  std::vector<MissingRun> missing = missingOf(p, states);
  if (!missing.empty()) {
    const std::string what = fmt::format("'{}': {} of {} runs are not done", o.out_dir, missing.size(), o.runs);
    throw IncompleteError(what, std::move(missing));
  }
  return writeSummaries(p, states, std::nullopt);
}

}  // namespace gso::campaign
