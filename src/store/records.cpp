#include "store/records.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "core/file_digest.h"
#include "core/version.h"
#include "store/csv.h"
#include "store/fields.h"
#include "store/json_file.h"
#include "store/stats.h"

namespace gso::store {

namespace fs = std::filesystem;

namespace {

Json nullable(const std::optional<double>& v) { return v ? Json(*v) : Json(); }

std::string difference(const char* key, const Json& before, const Json& now) {
  return fmt::format("{} was {}, now {}", key, before.dump(), now.dump());
}

Json gridJson(const std::vector<GridAxis>& grid) {
  Json g = Json::array();
  for (const GridAxis& a : grid) g.push_back({{"key", a.key}, {"values", a.values}});
  return g;
}

}  // namespace

// --- Program

Program Program::current() { return {"gso", kVersion, kGitDescribe, kSimbodyBuild}; }

Json Program::toJson() const {
  return {{"name", name}, {"version", version}, {"git", git}, {"physics_engine", physics_engine}};
}

Program Program::fromJson(const Json& j, const fs::path& file) {
  const Fields f(j, file, "the program");
  // Records of a gso before the physics engine's build was recorded lack it.
  return {f.string("name"), f.string("version"), f.string("git"),
          f.has("physics_engine") ? f.string("physics_engine") : ""};
}

// --- RunSummary

double RunSummary::value(Metric m) const {
  switch (m) {
    case Metric::MeanSpeed:
      return mean_speed;
    case Metric::StdSpeed:
      return std_speed;
    case Metric::MeanAbsOmegaZ:
      return mean_abs_omega_z;
    case Metric::StdAbsOmegaZ:
      return std_abs_omega_z;
    case Metric::Distance:
      return distance;
    case Metric::Displacement:
      return displacement;
    case Metric::SimulatedTime:
      return simulated_time;
    case Metric::RealTimeFactor:
      return real_time_factor;
    case Metric::PhysicsSteps:
      return static_cast<double>(physics_steps);
    case Metric::ControlSteps:
      return static_cast<double>(control_steps);
    case Metric::AirborneFraction:
      return airborne_fraction.value_or(std::nan(""));
    case Metric::SlipFraction:
      return slip_fraction.value_or(std::nan(""));
    case Metric::MeanSlipPower:
      return mean_slip_power.value_or(std::nan(""));
    case Metric::FirstRolling:
      return first_rolling_s.value_or(std::nan(""));
    case Metric::SpinFraction:
      return spin_fraction.value_or(std::nan(""));
    case Metric::MaxContactDepth:
      return max_contact_depth.value_or(std::nan(""));
    case Metric::SolverSweeps:
      return mean_solver_sweeps.value_or(std::nan(""));
    case Metric::SolverUnconverged:
      return solver_unconverged_fraction.value_or(std::nan(""));
    case Metric::FirstSustainedRolling:
    case Metric::SustainedReversalRate:
    case Metric::PhiResidualMedian:
    case Metric::PhiRange:
    case Metric::ReversalIntervalCv:
      break;  // a Barrel study's, of the trace (paper/analysis.h), not of a run's summary
  }
  GSO_CHECK(false, (std::string("the metric '") + metricName(m) + "' is not in a run's summary").c_str());
  return 0.0;
}

Json RunSummary::toJson() const {
  Json j = Json::object();
  for (const Metric m : runSummaryMetrics()) {
    const char* name = metricName(m);
    if (m == Metric::PhysicsSteps) {
      j[name] = physics_steps;
    } else if (m == Metric::ControlSteps) {
      j[name] = control_steps;
    } else if (m == Metric::FirstRolling) {
      j[name] = nullable(first_rolling_s);
    } else if (std::isnan(value(m)) &&
               (m == Metric::AirborneFraction || m == Metric::SlipFraction || m == Metric::MeanSlipPower ||
                m == Metric::SpinFraction || m == Metric::MaxContactDepth || m == Metric::SolverSweeps ||
                m == Metric::SolverUnconverged)) {
      continue;  // a record of a gso before these were measured: the keys stay absent
    } else {
      j[name] = value(m);
    }
  }
  return j;
}

RunSummary RunSummary::fromJson(const Json& j, const fs::path& file) {
  const Fields f(j, file, "the summary");
  RunSummary s;
  s.mean_speed = f.number(metricName(Metric::MeanSpeed));
  s.std_speed = f.number(metricName(Metric::StdSpeed));
  s.mean_abs_omega_z = f.number(metricName(Metric::MeanAbsOmegaZ));
  // Runs of an earlier gso did not record it; it only draws error bars.
  s.std_abs_omega_z = f.optionalNumber(metricName(Metric::StdAbsOmegaZ)).value_or(0.0);
  s.distance = f.number(metricName(Metric::Distance));
  s.displacement = f.number(metricName(Metric::Displacement));
  s.simulated_time = f.number(metricName(Metric::SimulatedTime));
  s.real_time_factor = f.number(metricName(Metric::RealTimeFactor));
  s.physics_steps = f.integer(metricName(Metric::PhysicsSteps));
  s.control_steps = f.integer(metricName(Metric::ControlSteps));
  // Absent in the runs of a gso before the contact was measured.
  s.airborne_fraction = f.optionalNumber(metricName(Metric::AirborneFraction));
  s.slip_fraction = f.optionalNumber(metricName(Metric::SlipFraction));
  s.mean_slip_power = f.optionalNumber(metricName(Metric::MeanSlipPower));
  s.first_rolling_s = f.optionalNumber(metricName(Metric::FirstRolling));
  s.spin_fraction = f.optionalNumber(metricName(Metric::SpinFraction));
  s.max_contact_depth = f.optionalNumber(metricName(Metric::MaxContactDepth));
  s.mean_solver_sweeps = f.optionalNumber(metricName(Metric::SolverSweeps));
  s.solver_unconverged_fraction = f.optionalNumber(metricName(Metric::SolverUnconverged));
  return s;
}

// --- RunRecord

Json RunRecord::sceneJson() const {
  return {{"scene", {{"name", scene_name}, {"file", scene_file}}}, {"seed", seed}, {"params", params}};
}

Json RunRecord::toJson() const {
  Json j = sceneJson();
  j["format"] = kFormat;
  j["program"] = program.toJson();
  j["started_utc"] = started_utc;
  if (!driver.empty()) j["driver"] = driver;  // absent for a run of the scene's controller, as always
  if (status == RunStatus::Diverged) {
    j["status"] = "diverged";
    j["error"] = error;
    j["time"] = time;
    j["quantity"] = quantity;
    return j;
  }
  j["status"] = "complete";
  j["wall_time_s"] = wall_time_s;
  j["summary"] = summary.toJson();
  j["trace"] = {{"file", trace.file}, {"rows", trace.rows}, {"bytes", trace.bytes}, {"fnv1a64", trace.fnv1a64}};
  j["summary_fnv1a64"] = summary_fnv1a64;
  return j;
}

RunRecord RunRecord::fromJson(const Json& j, const fs::path& file) {
  const Fields f(j, file, "the run's record");
  f.format(kFormat);
  RunRecord r;
  const Fields scene(f.object("scene"), file, "the scene");
  r.scene_name = scene.string("name");
  r.scene_file = scene.string("file");
  r.seed = f.integer("seed");
  r.params = f.object("params");
  r.program = Program::fromJson(f.object("program"), file);
  r.started_utc = f.has("started_utc") ? f.string("started_utc") : "";
  r.driver = f.has("driver") ? f.string("driver") : "";
  const std::string status = f.string("status");
  if (status == "diverged") {
    r.status = RunStatus::Diverged;
    r.error = f.string("error");
    r.time = f.number("time");
    r.quantity = f.has("quantity") ? f.string("quantity") : "";
    return r;
  }
  if (status != "complete") {
    throw UserError(
        fmt::format("{}: the run's record has status '{}', not 'complete' or 'diverged'", file.string(), status));
  }
  r.status = RunStatus::Complete;
  r.wall_time_s = f.number("wall_time_s");
  r.summary = RunSummary::fromJson(f.object("summary"), file);
  if (f.has("trace")) {
    const Fields t(f.object("trace"), file, "the trace's digest");
    r.trace.file = t.string("file");
    r.trace.rows = t.integer("rows");
    r.trace.bytes = t.unsignedInteger("bytes");
    r.trace.fnv1a64 = t.string("fnv1a64");
  }
  r.summary_fnv1a64 = f.has("summary_fnv1a64") ? f.string("summary_fnv1a64") : "";
  return r;
}

RunRecord RunRecord::read(const fs::path& file) { return fromJson(readJsonFile(file), file); }

// --- the completeness check

namespace {

// Why a run whose meta.json says complete is not (its trace is not the one meta.json describes, or its summary
// is not the one it was written with), or "".
std::string completeProblem(const fs::path& run_dir, const Json& meta) {
  if (!meta.value("summary_fnv1a64", Json()).is_string() || !meta.value("summary", Json()).is_object()) {
    return "its meta.json records no summary hash (written by an older gso)";
  }
  if (fnv1a64Of(meta["summary"].dump()) != meta["summary_fnv1a64"].get<std::string>()) {
    return "its meta.json's summary has another hash than it records (edited or damaged?)";
  }
  const Json trace = meta.value("trace", Json());
  if (!trace.is_object() || !trace.value("bytes", Json()).is_number_unsigned() ||
      !trace.value("fnv1a64", Json()).is_string()) {
    return "its meta.json records no trace size and hash (written by an older gso)";
  }
  std::error_code ec;
  const fs::path file = run_dir / kTraceFile;
  if (!fs::is_regular_file(file, ec)) return "its trace.csv is missing";
  if (fs::file_size(file, ec) != trace["bytes"].get<std::uint64_t>()) {
    return "its trace.csv has another size than its meta.json records (damaged?)";
  }
  if (digestFile(file.string()).fnv1a64 != trace["fnv1a64"].get<std::string>()) {
    return "its trace.csv has another hash than its meta.json records (damaged?)";
  }
  return "";
}

// The record in `file`, or why it cannot be read; nothing when there is no such file.
std::optional<Json> recordIn(const fs::path& file, std::string& problem) {
  std::error_code ec;
  if (fs::symlink_status(file, ec).type() == fs::file_type::not_found) return std::nullopt;
  try {
    return readJsonFile(file);
  } catch (const UserError& e) {
    problem = fmt::format("its {} is damaged: {}", file.filename().string(), e.what());
    return std::nullopt;
  }
}

// Why a record is not a run's (another format: a replay's meta.json, a batch's), or "".
std::string notARunRecord(const Json& record) {
  const Json format = record.value("format", Json());
  if (format == RunRecord::kFormat) return "";
  const std::string replay = format == kReplayFormat ? " (a replay's, which gso replay writes)" : "";
  return fmt::format("its meta.json is not a run's record: format {}{}, not \"{}\"",
                     format.is_null() ? "missing" : format.dump(), replay, RunRecord::kFormat);
}

RunCheck check(const fs::path& run_dir, const Json* params) {
  RunCheck c;
  const fs::path meta_file = run_dir / RunRecord::kCompleteFile;
  std::string problem;
  const std::optional<Json> meta = recordIn(meta_file, problem);
  if (meta || !problem.empty()) {
    c.had_complete_record = true;
    if (!meta) {
      c.reason = std::move(problem);
    } else if (std::string p = notARunRecord(*meta); !p.empty()) {
      c.reason = std::move(p);
      c.not_a_run = true;
    } else if (meta->value("status", Json()) != "complete") {
      c.reason = fmt::format("its meta.json is damaged: status {}, not \"complete\"",
                             meta->value("status", Json()).is_null() ? "missing" : meta->at("status").dump());
    } else if (params && meta->value("params", Json()) != *params) {
      c.reason = "its meta.json is from other parameters";
    } else if (std::string p = completeProblem(run_dir, *meta); !p.empty()) {
      c.reason = std::move(p);
    } else {
      try {
        c.record = RunRecord::fromJson(*meta, meta_file);
        c.state = RunCheck::State::Complete;
      } catch (const UserError& e) {
        c.reason = std::string("its meta.json is damaged: ") + e.what();
      }
    }
    return c;
  }
  const fs::path error_file = run_dir / RunRecord::kDivergedFile;
  if (const std::optional<Json> err = recordIn(error_file, problem)) {
    if (params && err->value("params", Json()) != *params) {
      c.reason = "its error.json is from other parameters";
      return c;
    }
    try {
      c.record = RunRecord::fromJson(*err, error_file);
      c.state = RunCheck::State::Failed;
    } catch (const UserError& e) {
      c.reason = std::string("its error.json is damaged: ") + e.what();
    }
    return c;
  }
  if (!problem.empty()) {
    c.reason = std::move(problem);
    return c;
  }
  std::error_code ec;
  c.reason = fs::exists(run_dir, ec) ? "not finished (no meta.json or error.json)" : "not run";
  return c;
}

}  // namespace

RunCheck checkRun(const fs::path& run_dir, const Json& params) { return check(run_dir, &params); }

RunCheck checkRunFiles(const fs::path& run_dir) { return check(run_dir, nullptr); }

RunRecord requireCompleteRun(const fs::path& run_dir) { return completeRecord(checkRunFiles(run_dir), run_dir); }

RunRecord completeRecord(RunCheck c, const fs::path& run_dir) {
  if (c.state == RunCheck::State::Complete) return std::move(*c.record);
  if (c.state == RunCheck::State::Failed) {
    throw UserError(fmt::format("'{}' holds a run that diverged at t = {} s ({}), not a complete run", run_dir.string(),
                                c.record->time, c.record->error));
  }
  if (c.not_a_run) throw UserError(fmt::format("'{}' is not a run: {}", run_dir.string(), c.reason));
  throw UserError(fmt::format("'{}' holds no complete run: {}{}", run_dir.string(), c.reason,
                              c.had_complete_record ? "; run it again" : " (run it with gso run first)"));
}

// --- Statistic

Statistic Statistic::of(const std::vector<double>& values) {
  const SampleStats s = describe(values);
  Statistic st;
  st.n = s.n;
  if (s.n > 0) st.mean = s.mean;
  if (s.n > 1) st.std = s.std;
  return st;
}

Json Statistic::toJson() const { return {{"n", n}, {"mean", nullable(mean)}, {"std", nullable(std)}}; }

Statistic Statistic::fromJson(const Json& j, const fs::path& file, const std::string& field) {
  const Fields f(j, file, "the statistic '" + field + "'");
  Statistic s;
  s.n = f.integer("n");
  s.mean = f.optionalNumber("mean");
  s.std = f.optionalNumber("std");
  return s;
}

// --- BatchRecord

Json BatchRecord::toJson() const {
  Json j = {{"format", kFormat}, {"scene_file", scene_file}, {"overrides", overrides},
            {"runs", runs},      {"seed0", seed0},           {"params", params}};
  if (override_values) j["override_values"] = *override_values;
  return j;
}

BatchRecord BatchRecord::fromJson(const Json& j, const fs::path& file) {
  const Fields f(j, file, "the batch record");
  f.format(kFormat);
  BatchRecord r;
  r.scene_file = f.string("scene_file");
  r.overrides = f.strings("overrides");
  if (f.has("override_values")) r.override_values = f.stringMap("override_values");
  r.runs = f.integerIn("runs", 1, kMaxRuns);
  // Its seeds seed0 .. seed0 + runs - 1 fit in a 64-bit seed.
  r.seed0 =
      f.integerIn("seed0", std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max() - r.runs + 1);
  r.params = f.object("params");
  return r;
}

BatchRecord BatchRecord::read(const fs::path& dir) {
  const fs::path file = dir / kFile;
  std::error_code ec;
  if (!fs::exists(file, ec)) throw UserError("'" + dir.string() + "' holds no batch (no batch.json)");
  return fromJson(readJsonFile(file), file);
}

std::vector<std::string> BatchRecord::differencesFrom(const BatchRecord& wanted) const {
  std::vector<std::string> diffs;
  if (scene_file != wanted.scene_file) diffs.push_back(difference("scene_file", scene_file, wanted.scene_file));
  if (override_values && wanted.override_values) {
    if (*override_values != *wanted.override_values) {
      diffs.push_back(difference("override_values", *override_values, *wanted.override_values));
    }
  } else if (overrides != wanted.overrides) {
    diffs.push_back(difference("overrides", overrides, wanted.overrides));
  }
  if (runs != wanted.runs) diffs.push_back(difference("runs", runs, wanted.runs));
  if (seed0 != wanted.seed0) diffs.push_back(difference("seed0", seed0, wanted.seed0));
  return diffs;
}

// --- BatchSummary

Json BatchSummary::toJson() const {
  Json fails = Json::array();
  for (const RunFailure& f : failures) fails.push_back({{"run", f.run}, {"seed", f.seed}, {"error", f.error}});
  Json stats = Json::object();
  for (const auto& [m, s] : statistics) stats[metricName(m)] = s.toJson();
  return {{"format", kFormat},  {"scene_file", scene_file}, {"overrides", overrides}, {"seed0", seed0},
          {"runs", runs},       {"complete", complete},     {"failed", failed},       {"failures", fails},
          {"statistics", stats}};
}

BatchSummary BatchSummary::fromJson(const Json& j, const fs::path& file) {
  const Fields f(j, file, "the batch summary");
  f.format(kFormat);
  BatchSummary s;
  s.scene_file = f.string("scene_file");
  s.overrides = f.strings("overrides");
  s.seed0 = f.integer("seed0");
  s.runs = f.integer("runs");
  if (s.runs < 1 || s.runs > kMaxRuns) f.fail("has a number of runs outside 1 to 1000000 in", "runs");
  s.complete = f.integer("complete");
  s.failed = f.integer("failed");
  for (const Json& e : f.array("failures")) {
    const Fields ff(e, file, "a failure");
    s.failures.push_back({ff.integer("run"), ff.integer("seed"), ff.has("error") ? ff.string("error") : ""});
  }
  const Json& stats = f.object("statistics");
  for (const Metric m : batchStatisticMetrics()) {
    const Fields sf(stats, file, "the statistics");
    s.statistics[m] = Statistic::fromJson(sf.object(metricName(m)), file, metricName(m));
  }
  return s;
}

BatchSummary BatchSummary::read(const fs::path& dir) {
  const fs::path file = dir / kFile;
  return fromJson(readJsonFile(file), file);
}

// --- BatchTiming

Json BatchTiming::toJson() const {
  Json rs = Json::array();
  for (const Run& r : runs) rs.push_back({{"run", r.run}, {"seed", r.seed}, {"wall_time_s", r.wall_time_s}});
  Json j = {{"format", kFormat}, {"runs", rs}, {"run_wall_time_sum_s", run_wall_time_sum_s}};
  if (batch_wall_time_s) j["batch_wall_time_s"] = *batch_wall_time_s;
  return j;
}

// --- SweepRecord

Json SweepRecord::toJson() const {
  Json cs = Json::array();
  for (const SweepCell& c : cells) cs.push_back({{"dir", c.dir}, {"values", c.values}});
  return {{"format", kFormat},
          {"scene_file", scene_file},
          {"override_values", override_values},
          {"overrides", overrides},
          {"grid", gridJson(grid)},
          {"runs", runs},
          {"seed0", seed0},
          {"cells", cs}};
}

SweepRecord SweepRecord::fromJson(const Json& j, const fs::path& file) {
  const Fields f(j, file, "the sweep record");
  f.format(kFormat);
  SweepRecord r;
  r.scene_file = f.string("scene_file");
  r.override_values = f.has("override_values") ? f.stringMap("override_values") : std::map<std::string, std::string>{};
  r.overrides = f.strings("overrides");
  for (const Json& a : f.array("grid")) {
    const Fields af(a, file, "a grid axis");
    r.grid.push_back({af.string("key"), af.strings("values")});
  }
  r.runs = f.integerIn("runs", 1, kMaxRuns);
  // Its seeds seed0 .. seed0 + runs - 1 fit in a 64-bit seed.
  r.seed0 =
      f.integerIn("seed0", std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max() - r.runs + 1);
  if (f.has("cells")) {
    for (const Json& c : f.array("cells")) {
      const Fields cf(c, file, "a cell");
      r.cells.push_back({cf.string("dir"), cf.stringMap("values")});
    }
  }
  return r;
}

SweepRecord SweepRecord::read(const fs::path& dir) {
  const fs::path file = dir / kFile;
  std::error_code ec;
  if (!fs::exists(file, ec)) throw UserError("'" + dir.string() + "' holds no sweep (no sweep.json)");
  return fromJson(readJsonFile(file), file);
}

std::vector<std::string> SweepRecord::differencesFrom(const SweepRecord& wanted) const {
  std::vector<std::string> diffs;
  if (scene_file != wanted.scene_file) diffs.push_back(difference("scene_file", scene_file, wanted.scene_file));
  if (override_values != wanted.override_values) {
    diffs.push_back(difference("override_values", override_values, wanted.override_values));
  }
  if (gridJson(grid) != gridJson(wanted.grid)) {
    diffs.push_back(difference("grid", gridJson(grid), gridJson(wanted.grid)));
  }
  if (runs != wanted.runs) diffs.push_back(difference("runs", runs, wanted.runs));
  if (seed0 != wanted.seed0) diffs.push_back(difference("seed0", seed0, wanted.seed0));
  return diffs;
}

// --- cells.csv

std::vector<CellStatistic> readCellsTable(const fs::path& dir, const std::vector<GridAxis>& grid,
                                          const std::string& table) {
  const fs::path file = dir / table;
  if (!fs::exists(file)) {
    throw UserError(fmt::format("'{}' does not exist: the sweep is not complete (gso merge {} says what is missing)",
                                file.string(), dir.string()));
  }
  CsvReader csv(file.string());
  std::vector<std::string> want;
  for (const GridAxis& a : grid) want.push_back(a.key);
  for (const char* c : {"metric", "n", "mean", "std"}) want.emplace_back(c);
  if (csv.header() != want) {
    throw UserError(fmt::format("'{}': header '{}', expected '{}'", file.string(), fmt::join(csv.header(), ","),
                                fmt::join(want, ",")));
  }
  const int keys = static_cast<int>(grid.size());
  // An empty mean or std is a cell without one (no complete run; a single run for std).
  auto number = [&](int column) {
    return csv.cell(column).empty() ? std::nan("") : csv.number(column, NonFinite::Reject);
  };
  std::vector<CellStatistic> rows;
  while (csv.next()) {
    CellStatistic c;
    for (int k = 0; k < keys; ++k) c.values[grid[static_cast<size_t>(k)].key] = std::string(csv.cell(k));
    c.metric = std::string(csv.cell(keys));
    c.n = static_cast<long long>(csv.number(keys + 1, NonFinite::Reject));
    c.mean = number(keys + 2);
    c.std = number(keys + 3);
    rows.push_back(std::move(c));
  }
  return rows;
}

}  // namespace gso::store
