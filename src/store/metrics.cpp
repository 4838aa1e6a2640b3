#include "store/metrics.h"

#include <fmt/format.h>

#include "core/error.h"

namespace gso::store {

namespace {

using M = Metric;

// In the enum's order (checked by metricInfo).
const std::vector<MetricInfo>& table() {
  static const std::vector<MetricInfo> kTable{
      {M::MeanSpeed, "mean_speed", "m/s", "|v|", "mean speed |v| per run [m/s]",
       "mean of the centre's speed |v| over the control steps"},
      {M::StdSpeed, "std_speed", "m/s", "std |v|", "std of |v| within a run [m/s]",
       "sample standard deviation of |v| over the control steps"},
      {M::MeanAbsOmegaZ, "mean_abs_omega_z", "rad/s", "|ω_z|", "mean |ω_z| per run [rad/s]",
       "mean of the magnitude of the angular velocity about the vertical over the control steps"},
      {M::StdAbsOmegaZ, "std_abs_omega_z", "rad/s", "std |ω_z|", "std of |ω_z| within a run [rad/s]",
       "sample standard deviation of |ω_z|"},
      {M::Distance, "distance", "m", "s", "distance rolled per run [m]",
       "path length of the centre on the ground: the sum of its horizontal moves "
       "from one control step to the next"},
      {M::Displacement, "displacement", "m", "d", "displacement per run [m]",
       "horizontal straight line from the start to the end"},
      {M::SimulatedTime, "simulated_time", "s", "T", "simulated time [s]", "simulated time at the end of the run"},
      {M::RealTimeFactor, "real_time_factor", "1", "T / wall", "real-time factor",
       "simulated time over the wall time of the loop"},
      {M::PhysicsSteps, "physics_steps", "1", "steps", "physics steps", "physics steps taken"},
      {M::ControlSteps, "control_steps", "1", "control steps", "control steps", "controller steps taken"},
      {M::AirborneFraction, "airborne_fraction", "1", "airborne", "fraction of control steps airborne",
       "fraction of the control steps after the first with no contact point on the ground"},
      {M::SlipFraction, "slip_fraction", "1", "slipping", "fraction of control steps slipping",
       fmt::format("fraction of the control steps after the first with a touching point sliding faster than {} m/s",
                   kSlipSpeed)},
      {M::MeanSlipPower, "mean_slip_power", "W", "P_slip", "mean friction power [W]",
       "mean power of the friction over the same steps"},
      {M::FirstRolling, "first_rolling_s", "s", "t_roll", "time to the first rolling window [s]",
       fmt::format("start of the first whole {}-s window whose mean |v| exceeds {} m/s; null when none does",
                   kRollingWindow, kRollingSpeed)},
      {M::SpinFraction, "spin_fraction", "1", "spinning", "fraction of control steps spinning",
       fmt::format("fraction of the control steps with |ω_z| above {} rad/s", kSpinningSpeed)},
      {M::MaxContactDepth, "max_contact_depth", "m", "δ_max", "deepest contact compression [m]",
       "the deepest a contact point was pressed into the ground over the run"},
      {M::SolverSweeps, "mean_solver_sweeps", "1", "sweeps", "impulse-solver sweeps per physics step",
       "mean over the physics steps of the sweeps their impulse solves (contacts, friction, stops) took"},
      {M::SolverUnconverged, "solver_unconverged_fraction", "1", "unconverged",
       "fraction of physics steps whose impulse solve did not converge",
       "fraction of the physics steps with an impulse solve stopped at its sweep limit before its tolerance"},
      {M::FirstSustainedRolling, "first_sustained_rolling_s", "s", "t_sustained",
       "time to the first sustained rolling [s]",
       "start of the first sustained rolling (|smoothed roll rate| >= 2 rad/s for 10 s); the run's duration when "
       "there is none"},
      {M::SustainedReversalRate, "sustained_reversals_per_10min", "1/(600 s)", "reversals / 10 min",
       "sustained reversals per 10 min",
       fmt::format("sustained reversals (two sustained rollings in opposite directions, the second within 60 s) "
                   "per {} s of the run",
                   kReversalRatePeriod)},
      {M::PhiResidualMedian, "phi_residual_median", "1", "median residual",
       "C's non-rotational part / rotational part (median over the counting window)",
       "median of phi_residual (how far C is from a rotation) over the counting window (BarrelRule::counting_s)"},
      {M::PhiRange, "phi_range", "rad", "φ range", "range of φ over the counting window [rad]",
       "range of the rotation angle φ of C over the counting window (BarrelRule::counting_s)"},
      {M::ReversalIntervalCv, "reversal_interval_cv", "1", "CV",
       "coefficient of variation of the intervals between reversals",
       "coefficient of variation of the intervals between sustained reversals (how regularly the sweep repeats); "
       "empty below three reversals"},
  };
  return kTable;
}

}  // namespace

const MetricInfo& metricInfo(Metric m) {
  const MetricInfo& info = table().at(static_cast<size_t>(m));
  GSO_CHECK(info.metric == m, "the metric table is in the enum's order");
  return info;
}

std::optional<Metric> metricNamed(std::string_view name) {
  for (const MetricInfo& info : table()) {
    if (name == info.name) return info.metric;
  }
  return std::nullopt;
}

const std::vector<Metric>& allMetrics() {
  static const std::vector<Metric> metrics = [] {
    std::vector<Metric> all;
    for (const MetricInfo& info : table()) all.push_back(info.metric);
    return all;
  }();
  return metrics;
}

const std::vector<Metric>& runSummaryMetrics() {
  static const std::vector<Metric> metrics{
      M::MeanSpeed,        M::StdSpeed,      M::MeanAbsOmegaZ,    M::StdAbsOmegaZ, M::Distance,
      M::Displacement,     M::SimulatedTime, M::RealTimeFactor,   M::PhysicsSteps, M::ControlSteps,
      M::AirborneFraction, M::SlipFraction,  M::MeanSlipPower,    M::FirstRolling, M::SpinFraction,
      M::MaxContactDepth,  M::SolverSweeps,  M::SolverUnconverged};
  return metrics;
}

const std::vector<Metric>& batchCsvMetrics() {
  static const std::vector<Metric> metrics{M::MeanSpeed, M::StdSpeed, M::MeanAbsOmegaZ, M::Distance};
  return metrics;
}

const std::vector<Metric>& batchStatisticMetrics() {
  static const std::vector<Metric> metrics{M::MeanSpeed, M::MeanAbsOmegaZ, M::Distance};
  return metrics;
}

const std::vector<Metric>& barrelMetrics() {
  static const std::vector<Metric> metrics{M::FirstSustainedRolling, M::SustainedReversalRate, M::PhiResidualMedian,
                                           M::PhiRange, M::ReversalIntervalCv};
  return metrics;
}

std::string metricNames(const std::vector<Metric>& metrics) {
  std::string s;
  for (const Metric m : metrics) s += (s.empty() ? "" : ", ") + std::string(metricName(m));
  return s;
}

std::string metricsTable(bool markdown) {
  auto in = [](const std::vector<Metric>& list, Metric m) {
    for (const Metric x : list) {
      if (x == m) return true;
    }
    return false;
  };
  std::string out = markdown ? "| metric | unit | written to | meaning |\n|---|---|---|---|\n" : "";
  for (const MetricInfo& info : table()) {
    std::vector<std::string> where;
    if (in(runSummaryMetrics(), info.metric)) where.emplace_back("meta.json");
    if (in(batchCsvMetrics(), info.metric)) where.emplace_back("summary.csv, runs.csv");
    if (in(batchStatisticMetrics(), info.metric)) where.emplace_back("summary.json, cells.csv");
    if (in(barrelMetrics(), info.metric))
      where.emplace_back("barrel_runs.csv, barrel_cells.csv; reproduce's summary.json");
    std::string files;
    for (const std::string& w : where) files += (files.empty() ? "" : "; ") + w;
    if (markdown) {
      std::string meaning;
      for (const char c : info.meaning) meaning += c == '|' ? std::string("\\|") : std::string(1, c);
      out += fmt::format("| `{}` | {} | {} | {} |\n", info.name, std::string(info.unit) == "1" ? "—" : info.unit, files,
                         meaning);
    } else {
      out += fmt::format("{}\t{}\t{}\t{}\n", info.name, info.unit, files, info.meaning);
    }
  }
  return out;
}

}  // namespace gso::store
