#include "campaign/sweep.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_lock.h"
#include "core/names.h"
#include "core/quote.h"
#include "run/scenes.h"
#include "store/csv.h"
#include "store/json_file.h"
#include "store/run_dirs.h"
#include "store/stats.h"

namespace gso::campaign {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kRunsTable = "runs.csv";
constexpr const char* kCellsTable = "cells.csv";

// Cell directories are named from the values, so a value is a plain number or word.
bool plainValue(const std::string& v) {
  if (v.empty() || v == "." || v == "..") return false;
  for (char c : v) {
    const bool ok = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '.' ||
                    c == '_' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return true;
}

store::SweepRecord sweepRecord(const SweepOptions& o, const run::SceneSource& source,
                               const std::vector<SweepCell>& cells) {
  store::SweepRecord r;
  r.scene_file = recordedScenePath(o.scene_file);
  r.override_values = overrideValues(source.open()->table.toJson(), o.overrides);
  r.overrides = o.overrides;
  r.grid = o.grid;
  r.runs = o.runs;
  r.seed0 = o.seed0;
  r.cells = cells;
  return r;
}

// Whether any cell of the recorded sweep holds a finished run.
bool holdsRuns(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator cell(dir, ec), end; !ec && cell != end; cell.increment(ec)) {
    if (cell->is_directory(ec) && holdsFinishedRuns(cell->path().string())) return true;
  }
  return false;
}

// Refuses a different sweep in an existing directory, naming what changed; a record whose sweep has no
// finished run protects nothing and may be replaced. Returns whether the record on disk is to be replaced.
bool checkSameSweep(const fs::path& dir, const store::SweepRecord& wanted) {
  const fs::path file = dir / store::SweepRecord::kFile;
  if (!fs::exists(file)) return false;
  const std::optional<json> read = store::readJsonFileIfValid(file);
  std::optional<store::SweepRecord> old;
  try {
    if (read) old = store::SweepRecord::fromJson(*read, file);
  } catch (const UserError&) {
  }
  if (!old) {
    throw UserError("'" + file.string() +
                    "' is not a sweep record (unreadable JSON); remove it or use another directory");
  }
  const std::vector<std::string> diffs = old->differencesFrom(wanted);
  if (diffs.empty()) return false;
  if (!holdsRuns(dir)) return true;
  throw UserError(fmt::format("'{}' holds a different sweep ({}: {}); use another output directory or remove it",
                              dir.string(), store::SweepRecord::kFile, fmt::join(diffs, "; ")));
}

// A cell's batch, its scene opened from the sweep's source (when there is one: a merge opens no scene).
BatchOptions cellBatch(const SweepOptions& o, const SweepCell& cell, const run::SceneSource* source) {
  BatchOptions b;
  b.scene_file = o.scene_file;
  b.overrides = o.overrides;
  std::vector<std::string> grid_values;
  for (const GridAxis& a : o.grid) grid_values.push_back(a.key + "=" + cell.values.at(a.key));
  b.overrides.insert(b.overrides.end(), grid_values.begin(), grid_values.end());
  if (source) b.source = source->with(grid_values);
  b.runs = o.runs;
  b.seed0 = o.seed0;
  b.jobs = o.jobs;
  b.out_dir = (fs::path(o.out_dir) / cell.dir).string();
  return b;
}

std::string csvNumber(const std::optional<double>& v) { return v ? fmt::format("{}", *v) : ""; }

// The tables over all cells, from the cells' summaries on disk.
void writeTables(const SweepOptions& o, const std::vector<SweepCell>& cells) {
  fmt::memory_buffer runs, stats;
  auto r = std::back_inserter(runs);
  auto c = std::back_inserter(stats);
  std::string keys;
  for (const GridAxis& a : o.grid) keys += a.key + ",";
  fmt::format_to(r, "{}run,seed,status", keys);
  for (const store::Metric m : store::batchCsvMetrics()) fmt::format_to(r, ",{}", store::metricName(m));
  fmt::format_to(r, "\n");
  fmt::format_to(c, "{}metric,n,mean,std\n", keys);
  for (const SweepCell& cell : cells) {
    std::string prefix;
    for (const GridAxis& a : o.grid) prefix += cell.values.at(a.key) + ",";
    const fs::path dir = fs::path(o.out_dir) / cell.dir;
    std::ifstream in(dir / "summary.csv", std::ios::binary);
    std::string line;
    if (!std::getline(in, line)) throw UserError("cannot read '" + (dir / "summary.csv").string() + "'");
    while (std::getline(in, line)) fmt::format_to(r, "{}{}\n", prefix, line);
    const store::BatchSummary summary = store::BatchSummary::read(dir);
    for (const store::Metric m : store::batchStatisticMetrics()) {
      const store::Statistic& s = summary.statistics.at(m);
      fmt::format_to(c, "{}{},{},{},{}\n", prefix, store::metricName(m), s.n, csvNumber(s.mean), csvNumber(s.std));
    }
  }
  writeFileAtomically((fs::path(o.out_dir) / kRunsTable).string(), fmt::to_string(runs));
  writeFileAtomically((fs::path(o.out_dir) / kCellsTable).string(), fmt::to_string(stats));
}

}  // namespace

GridAxis parseGridAxis(const std::string& text) {
  const size_t eq = text.find('=');
  GridAxis a;
  if (eq == std::string::npos || eq == 0) {
    throw UserError(fmt::format("--grid '{}': expected key=value1,value2,... (e.g. reward.scale=1.5,3)", text));
  }
  a.key = text.substr(0, eq);
  std::stringstream rest(text.substr(eq + 1));
  std::string v;
  while (std::getline(rest, v, ',')) a.values.push_back(v);
  if (!text.empty() && text.back() == ',') a.values.push_back("");
  if (a.values.empty()) throw UserError(fmt::format("--grid '{}': no values after '='", text));
  return a;
}

std::vector<SweepCell> sweepCells(const std::vector<GridAxis>& grid) {
  if (grid.empty()) throw UserError("a sweep needs at least one --grid key=values");
  std::set<std::string> keys;
  for (const GridAxis& a : grid) {
    if (!keys.insert(a.key).second) throw UserError(fmt::format("--grid: key '{}' is given twice", a.key));
    if (a.key == "seed") throw UserError("--grid: 'seed' is not a grid key: every cell runs seeds seed0 .. seed0+N-1");
    std::set<std::string> seen;
    for (const std::string& v : a.values) {
      if (!plainValue(v)) {
        throw UserError(fmt::format(
            "--grid {}: value '{}' is not a plain number or word (letters, digits, '.', '_', '+', '-')", a.key, v));
      }
      if (!seen.insert(v).second) throw UserError(fmt::format("--grid {}: value '{}' is given twice", a.key, v));
    }
  }
  std::vector<SweepCell> cells(1);
  for (const GridAxis& a : grid) {
    std::vector<SweepCell> next;
    for (const SweepCell& c : cells) {
      for (const std::string& v : a.values) {
        SweepCell n = c;
        n.dir += (n.dir.empty() ? "" : ",") + a.key + "=" + v;
        n.values[a.key] = v;
        next.push_back(std::move(n));
      }
    }
    cells = std::move(next);
  }
  // Each cell is a directory named from its values: the one name rule (core/names.h) refuses a name too long for a
  // file system here, before anything is written, rather than at the cell's mkdir.
  for (const SweepCell& c : cells) {
    if (!isPlainName(c.dir)) {
      throw UserError(
          fmt::format("--grid: the cell {} cannot name a directory ({})", quoteValue(c.dir), kPlainNameRule));
    }
  }
  return cells;
}

namespace {

// A sweep checked and ready to run: its scene read once, its cells' batches and its record.
struct PreparedSweep {
  run::SceneSource source;
  std::vector<SweepCell> cells;
  std::vector<BatchOptions> batches;
  store::SweepRecord record;
};

PreparedSweep prepareSweep(const SweepOptions& o) {
  PreparedSweep p;
  p.cells = sweepCells(o.grid);
  if (o.out_dir.empty()) throw UserError("a sweep needs an output directory (--out)");
  p.source = run::SceneSource(o.scene_file, o.overrides);
  // Each value on its own first, so that the error names it rather than the first cell holding it.
  for (const GridAxis& a : o.grid) {
    for (const std::string& v : a.values) p.source.open()->table.applyValue(a.key, v, "--grid");
  }
  for (const SweepCell& c : p.cells) p.batches.push_back(cellBatch(o, c, &p.source));
  for (const BatchOptions& b : p.batches) validateBatch(b);
  p.record = sweepRecord(o, p.source, p.cells);
  checkSameSweep(fs::path(o.out_dir), p.record);
  return p;
}

}  // namespace

void validateSweep(const SweepOptions& o) { prepareSweep(o); }

SweepResult runSweep(const SweepOptions& o) {
  const PreparedSweep p = prepareSweep(o);
  const fs::path dir(o.out_dir);
  ensureWritableDirectory(o.out_dir);
  ensureWritableDirectory((dir / store::kLockDir).string());
  // As a batch's (batch.cpp, createDirectory): every gso process working on the sweep holds its lock shared until it
  // is done, and the record is replaced only under the lock held alone, so two sweeps never both run in one place.
  FileLock lock(store::sweepLockPath(o.out_dir), FileLock::Mode::Shared);
  if (!lock.locked()) {
    throw UserError(fmt::format("'{}': another gso process is replacing its sweep record; try again", o.out_dir));
  }
  const std::string text = p.record.toJson().dump(2) + "\n";
  const fs::path record_file = dir / store::SweepRecord::kFile;
  if (!createFileExclusively(record_file.string(), text) && checkSameSweep(dir, p.record)) {
    if (!lock.change(FileLock::Mode::Exclusive)) {
      throw UserError(
          fmt::format("'{}' holds a different sweep that another gso process is running; wait for it, or "
                      "use another output directory",
                      o.out_dir));
    }
    writeFileAtomically(record_file.string(), text);
    lock.change(FileLock::Mode::Shared);
  }

  const std::vector<std::string> stale{(dir / kRunsTable).string(), (dir / kCellsTable).string()};
  const std::vector<BatchResult> results = runBatches(p.batches, o.jobs, o.shard, o.progress, stale);
  SweepResult r;
  r.cells = static_cast<long long>(p.cells.size());
  for (const BatchResult& b : results) {
    r.complete += b.complete;
    r.failed += b.failed;
    r.kept += b.skipped_existing;
    r.busy += b.busy;
  }
  if (!o.shard.whole() || r.busy > 0) return r;
  const SweepResult merged = mergeSweep(o.out_dir);
  r.complete = merged.complete;
  r.failed = merged.failed;
  r.summarised = true;
  return r;
}

SweepOptions readSweepRecord(const std::string& dir) {
  const store::SweepRecord r = store::SweepRecord::read(dir);
  SweepOptions o;
  o.scene_file = r.scene_file;
  o.overrides = r.overrides;
  o.grid = r.grid;
  o.runs = r.runs;
  o.seed0 = r.seed0;
  o.out_dir = dir;
  return o;
}

void requireCompleteSweep(const SweepOptions& o) {
  const std::string& dir = o.out_dir;
  const std::vector<SweepCell> cells = sweepCells(o.grid);
  std::vector<MissingRun> missing;
  for (const SweepCell& c : cells) {
    const BatchOptions b = cellBatch(o, c, nullptr);
    if (!fs::exists(fs::path(b.out_dir) / store::BatchRecord::kFile)) {
      for (long long i = 0; i < o.runs; ++i) {
        missing.push_back({(fs::path(b.out_dir) / store::runDirName(i, o.runs)).string(), o.seed0 + i, "not run"});
      }
      continue;
    }
    // The cell's batch must be the one the sweep runs there (its scene, overrides with the cell's values, runs and
    // seed0), as gso sweep refuses a directory holding another: a batch run there by hand is not the cell.
    store::BatchRecord wanted;
    wanted.scene_file = recordedScenePath(b.scene_file);
    wanted.overrides = b.overrides;
    wanted.runs = b.runs;
    wanted.seed0 = b.seed0;
    const std::vector<std::string> diffs = store::BatchRecord::read(b.out_dir).differencesFrom(wanted);
    if (!diffs.empty()) {
      throw UserError(
          fmt::format("'{}' holds a batch that is not the sweep's cell {} ({}: {}); remove it and run the "
                      "sweep again to run the cell",
                      b.out_dir, c.dir, store::BatchRecord::kFile, fmt::join(diffs, "; ")));
    }
    for (MissingRun& m : missingRuns(readBatchRecord(b.out_dir))) missing.push_back(std::move(m));
  }
  if (!missing.empty()) {
    const std::string what = fmt::format("'{}': {} of {} runs are not done", dir, missing.size(),
                                         o.runs * static_cast<long long>(cells.size()));
    throw IncompleteError(what, std::move(missing));
  }
}

SweepResult mergeSweep(const std::string& dir) {
  const SweepOptions o = readSweepRecord(dir);
  requireCompleteSweep(o);
  const std::vector<SweepCell> cells = sweepCells(o.grid);
  SweepResult r;
  r.cells = static_cast<long long>(cells.size());
  for (const SweepCell& c : cells) {
    const BatchResult b = mergeBatch(readBatchRecord(cellBatch(o, c, nullptr).out_dir));
    r.complete += b.complete;
    r.failed += b.failed;
  }
  writeTables(o, cells);
  r.summarised = true;
  return r;
}

}  // namespace gso::campaign
