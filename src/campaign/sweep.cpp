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
#include "run/scenes.h"
#include "store/csv.h"
#include "store/json_file.h"
#include "store/run_dirs.h"
#include "store/stats.h"

namespace gso::campaign {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kRecord = "sweep.json";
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

json gridJson(const std::vector<GridAxis>& grid) {
  json g = json::array();
  for (const GridAxis& a : grid) g.push_back({{"key", a.key}, {"values", a.values}});
  return g;
}

json sweepRecord(const SweepOptions& o) {
  return {{"format", "gso-sweep-1"},
          {"scene_file", recordedScenePath(o.scene_file)},
          {"override_values", overrideValues(o.scene_file, o.overrides)},
          {"overrides", o.overrides},
          {"grid", gridJson(o.grid)},
          {"runs", o.runs},
          {"seed0", o.seed0}};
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
bool checkSameSweep(const fs::path& file, const json& wanted) {
  if (!fs::exists(file)) return false;
  const std::optional<json> old = store::readJsonFileIfValid(file);
  if (!old)
    throw UserError("'" + file.string() +
                    "' is not a sweep record (unreadable JSON); remove it or use another directory");
  std::vector<std::string> diffs;
  for (const char* key : {"scene_file", "override_values", "grid", "runs", "seed0"}) {
    const json before = old->contains(key) ? (*old)[key] : json();
    if (before != wanted[key])
      diffs.push_back(fmt::format("{} was {}, now {}", key, before.dump(), wanted[key].dump()));
  }
  if (diffs.empty()) return false;
  if (!holdsRuns(file.parent_path())) return true;
  throw UserError(fmt::format("'{}' holds a different sweep ({}: {}); use another output directory or remove it",
                              file.parent_path().string(), kRecord, fmt::join(diffs, "; ")));
}

BatchOptions cellBatch(const SweepOptions& o, const SweepCell& cell) {
  BatchOptions b;
  b.scene_file = o.scene_file;
  b.overrides = o.overrides;
  for (const GridAxis& a : o.grid) b.overrides.push_back(a.key + "=" + cell.values.at(a.key));
  b.runs = o.runs;
  b.seed0 = o.seed0;
  b.jobs = o.jobs;
  b.out_dir = (fs::path(o.out_dir) / cell.dir).string();
  return b;
}

std::string csvNumber(const json& v) { return v.is_number() ? fmt::format("{}", v.get<double>()) : ""; }

// The tables over all cells, from the cells' summaries on disk.
void writeTables(const SweepOptions& o, const std::vector<SweepCell>& cells) {
  fmt::memory_buffer runs, stats;
  auto r = std::back_inserter(runs);
  auto c = std::back_inserter(stats);
  std::string keys;
  for (const GridAxis& a : o.grid) keys += a.key + ",";
  fmt::format_to(r, "{}run,seed,status,mean_speed,std_speed,mean_abs_omega_z,distance\n", keys);
  fmt::format_to(c, "{}metric,n,mean,std\n", keys);
  for (const SweepCell& cell : cells) {
    std::string prefix;
    for (const GridAxis& a : o.grid) prefix += cell.values.at(a.key) + ",";
    const fs::path dir = fs::path(o.out_dir) / cell.dir;
    std::ifstream in(dir / "summary.csv", std::ios::binary);
    std::string line;
    if (!std::getline(in, line)) throw UserError("cannot read '" + (dir / "summary.csv").string() + "'");
    while (std::getline(in, line)) fmt::format_to(r, "{}{}\n", prefix, line);
    const std::optional<json> summary = store::readJsonFileIfValid(dir / "summary.json");
    if (!summary || !(*summary)["statistics"].is_object()) {
      throw UserError("cannot read '" + (dir / "summary.json").string() + "'");
    }
    for (const std::string& m : cellMetrics()) {
      const json& s = (*summary)["statistics"][m];
      fmt::format_to(c, "{}{},{},{},{}\n", prefix, m, s.value("n", 0), csvNumber(s["mean"]), csvNumber(s["std"]));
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
  return cells;
}

void validateSweep(const SweepOptions& o) {
  const std::vector<SweepCell> cells = sweepCells(o.grid);
  if (o.out_dir.empty()) throw UserError("a sweep needs an output directory (--out)");
  for (const GridAxis& a : o.grid) {
    for (const std::string& v : a.values) {
      const auto scene = run::openScene(o.scene_file, o.overrides);
      scene->table.applyValue(a.key, v, "--grid");
    }
  }
  std::vector<BatchOptions> batches;
  for (const SweepCell& c : cells) batches.push_back(cellBatch(o, c));
  for (const BatchOptions& b : batches) validateBatch(b);
  checkSameSweep(fs::path(o.out_dir) / kRecord, sweepRecord(o));
}

SweepResult runSweep(const SweepOptions& o) {
  validateSweep(o);
  const std::vector<SweepCell> cells = sweepCells(o.grid);
  std::vector<BatchOptions> batches;
  for (const SweepCell& c : cells) batches.push_back(cellBatch(o, c));
  const fs::path dir(o.out_dir);
  const json record = sweepRecord(o);

  ensureWritableDirectory(o.out_dir);
  json full = record;
  full["cells"] = json::array();
  for (const SweepCell& c : cells) full["cells"].push_back({{"dir", c.dir}, {"values", c.values}});
  if (!createFileExclusively((dir / kRecord).string(), full.dump(2) + "\n") && checkSameSweep(dir / kRecord, record)) {
    writeFileAtomically((dir / kRecord).string(), full.dump(2) + "\n");
  }

  const std::vector<std::string> stale{(dir / kRunsTable).string(), (dir / kCellsTable).string()};
  const std::vector<BatchResult> results = runBatches(batches, o.jobs, o.shard, o.progress, stale);
  SweepResult r;
  r.cells = static_cast<long long>(cells.size());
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

const std::vector<std::string>& cellMetrics() {
  static const std::vector<std::string> metrics{"mean_speed", "mean_abs_omega_z", "distance"};
  return metrics;
}

std::vector<CellStatistic> readCellsTable(const std::string& dir, const std::string& table) {
  const SweepOptions o = readSweepRecord(dir);
  const fs::path file = fs::path(dir) / table;
  if (!fs::exists(file)) {
    throw UserError(fmt::format("'{}' does not exist: the sweep is not complete (gso merge {} says what is missing)",
                                file.string(), dir));
  }
  store::CsvReader csv(file.string());
  std::vector<std::string> want;
  for (const GridAxis& a : o.grid) want.push_back(a.key);
  for (const char* c : {"metric", "n", "mean", "std"}) want.emplace_back(c);
  if (csv.header() != want) {
    throw UserError(fmt::format("'{}': header '{}', expected '{}'", file.string(), fmt::join(csv.header(), ","),
                                fmt::join(want, ",")));
  }
  const int keys = static_cast<int>(o.grid.size());
  // An empty mean or std is a cell without one (no complete run; a single run for std).
  auto number = [&](int column) {
    return csv.cell(column).empty() ? std::nan("") : csv.number(column, store::NonFinite::Reject);
  };
  std::vector<CellStatistic> rows;
  while (csv.next()) {
    CellStatistic c;
    for (int k = 0; k < keys; ++k) c.values[o.grid[static_cast<size_t>(k)].key] = std::string(csv.cell(k));
    c.metric = std::string(csv.cell(keys));
    c.n = static_cast<long long>(csv.number(keys + 1, store::NonFinite::Reject));
    c.mean = number(keys + 2);
    c.std = number(keys + 3);
    rows.push_back(std::move(c));
  }
  return rows;
}

SweepOptions readSweepRecord(const std::string& dir) {
  const fs::path file = fs::path(dir) / kRecord;
  if (!fs::exists(file)) throw UserError("'" + dir + "' holds no sweep (no sweep.json)");
  const std::optional<json> j = store::readJsonFileIfValid(file);
  SweepOptions o;
  try {
    if (!j || j->value("format", "") != "gso-sweep-1") throw UserError("");
    o.scene_file = (*j)["scene_file"].get<std::string>();
    o.overrides = (*j)["overrides"].get<std::vector<std::string>>();
    for (const json& a : (*j)["grid"])
      o.grid.push_back({a["key"].get<std::string>(), a["values"].get<std::vector<std::string>>()});
    o.runs = (*j)["runs"].get<long long>();
    o.seed0 = (*j)["seed0"].get<long long>();
  } catch (const std::exception&) {
    throw UserError("'" + file.string() + "' is not a gso sweep record");
  }
  o.out_dir = dir;
  return o;
}

SweepResult mergeSweep(const std::string& dir) {
  const SweepOptions o = readSweepRecord(dir);
  const std::vector<SweepCell> cells = sweepCells(o.grid);
  std::vector<MissingRun> missing;
  for (const SweepCell& c : cells) {
    const BatchOptions b = cellBatch(o, c);
    if (!fs::exists(fs::path(b.out_dir) / "batch.json")) {
      for (long long i = 0; i < o.runs; ++i) {
        missing.push_back({(fs::path(b.out_dir) / store::runDirName(i, o.runs)).string(), o.seed0 + i, "not run"});
      }
      continue;
    }
    for (MissingRun& m : missingRuns(readBatchRecord(b.out_dir))) missing.push_back(std::move(m));
  }
  if (!missing.empty()) {
    const std::string what = fmt::format("'{}': {} of {} runs are not done", dir, missing.size(),
                                         o.runs * static_cast<long long>(cells.size()));
    throw IncompleteError(what, std::move(missing));
  }
  SweepResult r;
  r.cells = static_cast<long long>(cells.size());
  for (const SweepCell& c : cells) {
    const BatchResult b = mergeBatch(readBatchRecord(cellBatch(o, c).out_dir));
    r.complete += b.complete;
    r.failed += b.failed;
  }
  writeTables(o, cells);
  r.summarised = true;
  return r;
}

}  // namespace gso::campaign
