// The records gso keeps, typed: each with one JSON writer (toJson) and one reader (fromJson) that checks every
// field it reads and names the file and the field when one is missing or of the wrong type. The JSON text of a
// record is what it always was, so that runs of an earlier gso are read and kept; each record's "format" names
// its version.
//   meta.json, error.json   RunRecord         (run/run.cpp writes; campaign, paper and replay read)
//   batch.json              BatchRecord       (campaign/batch.cpp)
//   summary.json            BatchSummary      (of a batch; campaign/batch.cpp writes, paper reads)
//   timing.json             BatchTiming
//   sweep.json              SweepRecord       (campaign/sweep.cpp)
//   cells.csv               CellStatistic     (a sweep's table; barrel_cells.csv has its layout)
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "store/metrics.h"

namespace gso::store {

using Json = nlohmann::json;

// What made an output: meta.json's and summary.json's "program".
struct Program {
  std::string name, version, git, physics_engine;
  static Program current();  // this gso
  Json toJson() const;
  static Program fromJson(const Json& j, const std::filesystem::path& file);
};

// A run's summary: the metrics of runSummaryMetrics(), as meta.json's "summary" holds them.
struct RunSummary {
  double mean_speed = 0.0;        // [m/s]
  double std_speed = 0.0;         // [m/s]
  double mean_abs_omega_z = 0.0;  // [rad/s]
  double std_abs_omega_z = 0.0;   // [rad/s]
  double distance = 0.0;          // [m]
  double displacement = 0.0;      // [m]
  double simulated_time = 0.0;    // [s]
  double real_time_factor = 0.0;
  long long physics_steps = 0;
  long long control_steps = 0;
  // The contact's measures; none in the records of a gso before they were measured.
  std::optional<double> airborne_fraction;
  std::optional<double> slip_fraction;
  std::optional<double> mean_slip_power;  // [W]
  std::optional<double> first_rolling_s;  // [s] none when the robot never rolls
  // None in the records of a gso before they were measured.
  std::optional<double> spin_fraction;
  std::optional<double> max_contact_depth;  // [m]
  // The impulse solver's work; none in the records of a gso before it was counted.
  std::optional<double> mean_solver_sweeps;
  std::optional<double> solver_unconverged_fraction;

  // The metric's value (NaN for one the record lacks: FirstRolling when the robot never rolled, the contact's in
  // an older record); GSO_CHECK fails for a metric a run's summary does not hold (the Barrel's).
  double value(Metric m) const;
  Json toJson() const;
  static RunSummary fromJson(const Json& j, const std::filesystem::path& file);
};

// A run directory's files, named once: the trace, and (RunRecord) the records of a complete and a diverged run.
inline constexpr const char* kTraceFile = "trace.csv";
// The format of the meta.json that gso replay writes beside its trace: a replay's record, not a run's.
inline constexpr const char* kReplayFormat = "gso-replay-1";

// The trace a complete run's meta.json vouches for.
struct TraceDigest {
  std::string file = kTraceFile;
  long long rows = 0;
  std::uint64_t bytes = 0;
  std::string fnv1a64;
};

enum class RunStatus { Complete, Diverged };

// meta.json (a complete run) or error.json (a diverged one).
struct RunRecord {
  static constexpr const char* kFormat = "gso-run-1";
  static constexpr const char* kCompleteFile = "meta.json";
  static constexpr const char* kDivergedFile = "error.json";

  std::string scene_name, scene_file;
  long long seed = 0;
  Json params = Json::object();  // every parameter of the scene, by key (ParamTable::toJson)
  Program program;
  std::string started_utc;
  std::string driver;  // "" (the scene's controller) or "external" (motors set from outside, gso.Simulation)
  RunStatus status = RunStatus::Complete;
  // A complete run:
  double wall_time_s = 0.0;
  RunSummary summary;
  TraceDigest trace;
  std::string summary_fnv1a64;  // the hash of the summary's compact JSON text, as written
  // A diverged run:
  std::string error;
  double time = 0.0;     // [s] when it diverged
  std::string quantity;  // what diverged

  Json toJson() const;
  // {"scene": {"name", "file"}, "seed", "params"}: the part of the record that names what ran (a replay's
  // meta.json has it too).
  Json sceneJson() const;
  // Throws UserError naming the file and the field.
  static RunRecord fromJson(const Json& j, const std::filesystem::path& file);
  static RunRecord read(const std::filesystem::path& file);
};

// What a run directory holds, checked against its record: the one check of a run's files, which filming, reading
// (gso.open_run), merging, resuming and analysing all make. Complete: meta.json says complete, its summary has the
// hash it records and trace.csv the size and hash (so a trace cut short, with rows dropped or swapped for another
// run's, is never taken for the run). Failed: a readable error.json. Missing: anything else, with why (a damaged
// meta.json or error.json is named as damaged, with what is wrong).
struct RunCheck {
  enum class State { Complete, Failed, Missing } state = State::Missing;
  std::optional<RunRecord> record;  // the run's meta.json or error.json, when Complete or Failed
  std::string reason;               // when Missing
  // Only for Missing: there is a meta.json, but stale or damaged (a batch says why it runs the run again).
  bool had_complete_record = false;
  // Only for Missing: its meta.json is another record than a run's (a replay's, say).
  bool not_a_run = false;
};
RunCheck checkRunFiles(const std::filesystem::path& run_dir);
// checkRunFiles, and the record's parameters must be `params` (what a batch or sweep should have run).
RunCheck checkRun(const std::filesystem::path& run_dir, const Json& params);
// The record of the complete run in run_dir, by checkRunFiles; else UserError naming the directory and why.
RunRecord requireCompleteRun(const std::filesystem::path& run_dir);
// The same of a check already made of run_dir.
RunRecord completeRecord(RunCheck check, const std::filesystem::path& run_dir);

// A statistic over runs, as summary.json and cells.csv hold it: no mean without a run, no std below two.
struct Statistic {
  long long n = 0;
  std::optional<double> mean, std;
  static Statistic of(const std::vector<double>& values);  // in index order, so the digits never vary
  Json toJson() const;
  static Statistic fromJson(const Json& j, const std::filesystem::path& file, const std::string& field);
};

// batch.json: what makes a batch the same batch.
struct BatchRecord {
  static constexpr const char* kFormat = "gso-batch-1";
  static constexpr const char* kFile = "batch.json";
  std::string scene_file;              // absolute and normalised (campaign::recordedScenePath)
  std::vector<std::string> overrides;  // as typed
  // The value each override gives its key (JSON text), so two spellings of one batch compare equal; absent
  // in the records of an older gso.
  std::optional<std::map<std::string, std::string>> override_values;
  long long runs = 0, seed0 = 0;
  Json params = Json::object();  // of the first run

  Json toJson() const;
  static BatchRecord fromJson(const Json& j, const std::filesystem::path& file);
  static BatchRecord read(const std::filesystem::path& dir);  // dir/batch.json; "holds no batch" without one
  // "runs was 2, now 3" for each field of the batch's identity (scene file, overrides, runs, seed0) that
  // differs; empty for the same batch. Records without override_values compare their overrides as typed.
  std::vector<std::string> differencesFrom(const BatchRecord& wanted) const;
};

struct RunFailure {
  long long run = 0, seed = 0;
  std::string error;
};

// More runs than this in one batch is a typo, and would only fill memory with the plan.
inline constexpr long long kMaxRuns = 1000000;

// A batch's summary.json: byte for byte the same for the same batch, on any machines and shards.
struct BatchSummary {
  static constexpr const char* kFormat = "gso-batch-summary-2";
  static constexpr const char* kFile = "summary.json";
  std::string scene_file;
  std::vector<std::string> overrides;
  long long seed0 = 0, runs = 0, complete = 0, failed = 0;
  std::vector<RunFailure> failures;
  std::map<Metric, Statistic> statistics;  // of batchStatisticMetrics()

  Json toJson() const;
  static BatchSummary fromJson(const Json& j, const std::filesystem::path& file);
  static BatchSummary read(const std::filesystem::path& dir);  // dir/summary.json
};

// A batch's timing.json: what differs between two identical batches.
struct BatchTiming {
  static constexpr const char* kFormat = "gso-batch-timing-1";
  struct Run {
    long long run = 0, seed = 0;
    double wall_time_s = 0.0;
  };
  std::vector<Run> runs;
  double run_wall_time_sum_s = 0.0;
  std::optional<double> batch_wall_time_s;  // none when merged
  Json toJson() const;
};

struct GridAxis {
  std::string key;
  std::vector<std::string> values;  // as typed
};

struct SweepCell {
  std::string dir;                            // the cell's directory name
  std::map<std::string, std::string> values;  // grid key -> value
};

// sweep.json.
struct SweepRecord {
  static constexpr const char* kFormat = "gso-sweep-1";
  static constexpr const char* kFile = "sweep.json";
  std::string scene_file;
  std::map<std::string, std::string> override_values;
  std::vector<std::string> overrides;
  std::vector<GridAxis> grid;
  long long runs = 0, seed0 = 0;
  std::vector<SweepCell> cells;

  Json toJson() const;
  static SweepRecord fromJson(const Json& j, const std::filesystem::path& file);
  static SweepRecord read(const std::filesystem::path& dir);  // dir/sweep.json; "holds no sweep" without one
  // As BatchRecord's: scene file, override values, grid, runs, seed0.
  std::vector<std::string> differencesFrom(const SweepRecord& wanted) const;
};

// One row of cells.csv (or of barrel_cells.csv, which has its layout).
struct CellStatistic {
  std::map<std::string, std::string> values;  // grid key -> value
  std::string metric;
  long long n = 0;
  double mean = 0, std = 0;  // NaN where the table has none (no complete run; one run for std)
};

// dir/table as written for a complete sweep with this grid; throws UserError when it is missing or malformed.
std::vector<CellStatistic> readCellsTable(const std::filesystem::path& dir, const std::vector<GridAxis>& grid,
                                          const std::string& table);

}  // namespace gso::store
