#include "experiment/batch.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "experiment/progress.h"
#include "experiment/run.h"
#include "experiment/run_dirs.h"
#include "experiment/scenes.h"
#include "experiment/stats.h"
#include "scene/scene_params.h"

namespace gso::experiment {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kSeedSource = "batch seed";

// The metrics summarised over complete runs, as named in meta.json's "summary".
constexpr const char* kStatistics[] = {"mean_speed", "mean_abs_omega_z", "distance"};
constexpr const char* kCsvColumns[] = {"mean_speed", "std_speed", "mean_abs_omega_z", "distance"};

std::unique_ptr<Scene> loadRunScene(const BatchOptions& o, long long seed) {
  auto scene = openScene(o.scene_file, o.overrides);
  scene->table.applyValue("seed", std::to_string(seed), kSeedSource);
  return scene;
}

// A file that cannot be read or parsed counts as absent: run files are written atomically, so such a file
// was damaged outside gso and the run is redone.
std::optional<json> readJson(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

json batchRecord(const BatchOptions& o) {
  return {{"format", "gso-batch-1"},
          {"scene_file", o.scene_file},
          {"overrides", o.overrides},
          {"runs", o.runs},
          {"seed0", o.seed0}};
}

// Refuses to mix two different batches in one directory; the params may differ (an edited scene file),
// which only reruns the affected runs.
void checkSameBatch(const fs::path& file, const json& wanted) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return;
  const json old = json::parse(in, nullptr, false);
  if (old.is_discarded() || !old.is_object()) {
    throw UserError(
        fmt::format("'{}' is not a batch record (unreadable JSON); remove it or use another "
                    "output directory",
                    file.string()));
  }
  std::vector<std::string> diffs;
  for (const char* key : {"scene_file", "overrides", "runs", "seed0"}) {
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
}

enum class Outcome { Kept, Complete, Failed };

struct RunReport {
  Outcome outcome = Outcome::Failed;
  std::string error;
  std::string note;  // why an existing complete run was redone
  double wall_time = 0.0;
};

RunReport doRun(const BatchOptions& o, long long index) {
  const long long seed = o.seed0 + index;
  const auto scene = loadRunScene(o, seed);
  const fs::path dir = fs::path(o.out_dir) / runDirName(index, o.runs);

  RunReport report;
  if (const std::optional<json> meta = readJson(dir / "meta.json")) {
    if (meta->value("status", "") == "complete" && meta->contains("params")) {
      if ((*meta)["params"] == scene->table.toJson()) {
        report.outcome = Outcome::Kept;
        return report;
      }
      report.note = "its meta.json has other parameters than this batch; running it again";
    }
  }
  // Whatever is left (a partial trace, *.tmp, an old error.json) belongs to an unfinished or stale run.
  fs::remove_all(dir);
  RunOptions ro;
  ro.out_dir = dir.string();
  const RunResult r = runScene(*scene, ro);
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
  const SampleStats s = describe(v);
  return {{"n", s.n}, {"mean", s.n > 0 ? json(s.mean) : json()}, {"std", s.n > 1 ? json(s.std) : json()}};
}

// Reads every run's files back from disk, so a resumed batch is summarised exactly like one that ran through.
BatchResult writeSummaries(const BatchOptions& o, double batch_wall_time) {
  BatchResult result;
  fmt::memory_buffer csv;
  auto out = std::back_inserter(csv);
  fmt::format_to(out, "run,seed,status,mean_speed,std_speed,mean_abs_omega_z,distance,wall_time\n");
  json failures = json::array();
  std::vector<double> values[std::size(kStatistics)];
  double run_wall_sum = 0.0;

  for (long long i = 0; i < o.runs; ++i) {
    const long long seed = o.seed0 + i;
    const fs::path dir = fs::path(o.out_dir) / runDirName(i, o.runs);
    const std::optional<json> meta = readJson(dir / "meta.json");
    if (meta && meta->value("status", "") == "complete") {
      const fs::path file = dir / "meta.json";
      const json& s = meta->contains("summary") ? (*meta)["summary"] : json::object();
      fmt::format_to(out, "{},{},complete", i, seed);
      for (const char* key : kCsvColumns) fmt::format_to(out, ",{}", number(s, key, file));
      const double wall = number(*meta, "wall_time_s", file);
      fmt::format_to(out, ",{}\n", wall);
      for (size_t k = 0; k < std::size(kStatistics); ++k) {
        values[k].push_back(number(s, kStatistics[k], file));
      }
      run_wall_sum += wall;
      ++result.complete;
      continue;
    }
    const std::optional<json> err = readJson(dir / "error.json");
    std::string reason = "no meta.json or error.json in " + dir.string();
    if (err && err->contains("error") && (*err)["error"].is_string()) {
      reason = (*err)["error"].get<std::string>();
    }
    fmt::format_to(out, "{},{},failed,,,,,\n", i, seed);
    failures.push_back({{"run", i}, {"seed", seed}, {"error", reason}});
    ++result.failed;
  }

  json summary = {{"format", "gso-batch-summary-1"},
                  {"scene_file", o.scene_file},
                  {"overrides", o.overrides},
                  {"seed0", o.seed0},
                  {"runs", o.runs},
                  {"complete", result.complete},
                  {"failed", result.failed},
                  {"failures", failures}};
  json stats = json::object();
  for (size_t k = 0; k < std::size(kStatistics); ++k) stats[kStatistics[k]] = statistics(values[k]);
  summary["statistics"] = stats;
  // Everything that differs between two identical batches lives here, so the rest compares byte for byte.
  summary["timing"] = {{"run_wall_time_sum_s", run_wall_sum}, {"batch_wall_time_s", batch_wall_time}};

  const fs::path dir(o.out_dir);
  writeFileAtomically((dir / "summary.csv").string(), fmt::to_string(csv));
  writeFileAtomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  return result;
}

}  // namespace

BatchResult runBatch(const BatchOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Every refusal happens here, on the calling thread, before anything is written.
  if (o.runs < 1) throw UserError(fmt::format("--runs must be at least 1, got {}", o.runs));
  if (o.jobs < 0) throw UserError(fmt::format("--jobs must be at least 0 (0: one per core), got {}", o.jobs));
  if (o.out_dir.empty()) throw UserError("a batch needs an output directory");
  if (o.seed0 >= 0 && o.runs - 1 > std::numeric_limits<long long>::max() - o.seed0) {
    throw UserError(fmt::format("seeds {} and {} more do not fit in a 64-bit seed", o.seed0, o.runs - 1));
  }
  const auto first = openScene(o.scene_file, o.overrides);
  first->table.applyValue("seed", std::to_string(o.seed0 + o.runs - 1), kSeedSource);
  first->table.applyValue("seed", std::to_string(o.seed0), kSeedSource);

  const fs::path dir(o.out_dir);
  const bool dir_existed = fs::exists(dir);
  ensureWritableDirectory(o.out_dir);
  const fs::path record_file = dir / "batch.json";
  const bool record_existed = fs::exists(record_file);
  json record = batchRecord(o);
  checkSameBatch(record_file, record);
  record["params"] = first->table.toJson();
  writeFileAtomically(record_file.string(), record.dump(2) + "\n");
  // Summaries exist only for a finished batch; a stale one must not describe an interrupted directory.
  for (const char* stale : {"summary.csv", "summary.json"}) fs::remove(dir / stale);

  unsigned hw = std::thread::hardware_concurrency();
  const long long jobs = std::min<long long>(o.jobs > 0 ? o.jobs : std::max(1u, hw), o.runs);

  const bool bar_on = o.progress && ProgressBar::stderrIsTerminal();
  const bool lines_on = o.progress && !bar_on;
  ProgressBar bar(bar_on, static_cast<double>(o.runs), "runs");
  std::atomic<long long> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;  // guards everything below and stderr
  long long done = 0, ran = 0, kept = 0, failed = 0;
  std::exception_ptr error;

  auto worker = [&] {
    while (!stop.load()) {
      const long long i = next.fetch_add(1);
      if (i >= o.runs) return;
      RunReport r;
      try {
        r = doRun(o, i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      const std::string name = runDirName(i, o.runs);
      if (!r.note.empty()) std::fprintf(stderr, "%s: %s\n", name.c_str(), r.note.c_str());
      ++done;
      if (r.outcome == Outcome::Kept) ++kept;
      if (r.outcome != Outcome::Kept) ++ran;
      if (r.outcome == Outcome::Failed) ++failed;
      if (lines_on && r.outcome == Outcome::Complete) {
        std::fprintf(stderr, "%s (seed %lld): complete in %.2f s [%lld/%lld]\n", name.c_str(), o.seed0 + i, r.wall_time,
                     done, o.runs);
      } else if (lines_on && r.outcome == Outcome::Failed) {
        std::fprintf(stderr, "%s (seed %lld): failed: %s [%lld/%lld]\n", name.c_str(), o.seed0 + i, r.error.c_str(),
                     done, o.runs);
      }
      bar.update(static_cast<double>(done), failed > 0 ? fmt::format("{} failed", failed) : "");
    }
  };
  std::vector<std::thread> pool;
  for (long long k = 0; k < jobs; ++k) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  bar.finish();

  if (error) {
    // A refusal that only runScene could make leaves nothing behind when this call created the directory.
    if (ran == 0 && kept == 0 && !record_existed) {
      fs::remove(record_file);
      std::error_code ec;
      if (!dir_existed) fs::remove(dir, ec);  // only if empty
    }
    std::rethrow_exception(error);
  }
  if (lines_on && kept > 0) std::fprintf(stderr, "kept %lld complete runs of an earlier batch\n", kept);

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BatchResult result = writeSummaries(o, wall);
  result.skipped_existing = kept;
  return result;
}

}  // namespace gso::experiment
