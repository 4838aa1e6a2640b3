// The one table of what gso measures per run: each metric's name (as meta.json, the CSV tables, `--metric` and
// summary.json spell it), unit, symbol and meaning. The records (records.h), the batch and sweep tables, the
// figures and the report all name metrics through it, so a misspelt metric is a compile error (an enumerator)
// or a refused name (metricNamed), never a silent "n/a".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gso::store {

enum class Metric {
  // Of every run, in meta.json's "summary" (run/run.cpp computes them).
  MeanSpeed,
  StdSpeed,
  MeanAbsOmegaZ,
  StdAbsOmegaZ,
  Distance,
  Displacement,
  SimulatedTime,
  RealTimeFactor,
  PhysicsSteps,
  ControlSteps,
  AirborneFraction,
  SlipFraction,
  MeanSlipPower,
  FirstRolling,
  SpinFraction,
  MaxContactDepth,
  SolverSweeps,
  SolverUnconverged,
  // Of a Barrel run, from its trace (paper/analysis.h, BarrelRule).
  FirstSustainedRolling,
  SustainedReversalRate,
  PhiResidualMedian,
  PhiRange,
  ReversalIntervalCv,
};

struct MetricInfo {
  Metric metric;
  const char* name;     // "mean_speed"
  const char* unit;     // "m/s"; "1" for a pure number
  const char* symbol;   // "|v|", as the report writes it
  const char* label;    // a figure's axis: "mean speed |v| per run [m/s]"
  std::string meaning;  // how it is computed, in a sentence
};

const MetricInfo& metricInfo(Metric m);
inline const char* metricName(Metric m) { return metricInfo(m).name; }

// The metric of that name, or nothing.
std::optional<Metric> metricNamed(std::string_view name);

// Every metric, in the table's (and the enum's) order: what `gso metrics` and Python's gso.metrics() list.
const std::vector<Metric>& allMetrics();
// meta.json's "summary", in the table's order.
const std::vector<Metric>& runSummaryMetrics();
// The columns of a batch's summary.csv and a sweep's runs.csv, after run, seed and status.
const std::vector<Metric>& batchCsvMetrics();
// The statistics of a batch's summary.json and the metrics of a sweep's cells.csv.
const std::vector<Metric>& batchStatisticMetrics();
// The measures of a Barrel study (barrel_runs.csv, barrel_cells.csv) and of the reproduction's Fig. 2.
const std::vector<Metric>& barrelMetrics();

// The table as `gso metrics` prints it: one line per metric (name, unit, where it is written, meaning), tab-separated
// or as a Markdown table (the README's).
std::string metricsTable(bool markdown);

// "mean_speed, mean_abs_omega_z, distance": the names of `metrics`, for messages.
std::string metricNames(const std::vector<Metric>& metrics);

// The thresholds the metrics are computed with.
inline constexpr double kSlipSpeed = 0.01;            // [m/s] SlipFraction: a touching point slides faster
inline constexpr double kRollingSpeed = 0.5;          // [m/s] FirstRolling: a window's mean |v| beyond this
inline constexpr double kRollingWindow = 60.0;        // [s] FirstRolling: the windows, from t = 0
inline constexpr double kSpinningSpeed = 3.0;         // [rad/s] SpinFraction: |w_z| beyond this
inline constexpr double kReversalRatePeriod = 600.0;  // [s] SustainedReversalRate: reversals per this time

}  // namespace gso::store
