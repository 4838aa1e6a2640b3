#include "paper/analysis.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "paper/experiments.h"
#include "run/record.h"
#include "store/csv.h"
#include "store/json_file.h"
#include "store/metrics.h"
#include "store/run_dirs.h"
#include "store/stats.h"

namespace gso::paper {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double number(const json& j, const std::string& path, const fs::path& file, const std::string& where) {
  const json* v = store::findPath(j, path);
  if (!v || !v->is_number()) throw UserError(fmt::format("{}: {} has no number '{}'", file.string(), where, path));
  return v->get<double>();
}

}  // namespace

TraceTiming readTraceTiming(const std::string& run_dir) {
  const fs::path file = fs::path(run_dir) / store::RunRecord::kCompleteFile;
  const json meta = store::readJsonFile(file);
  if (!meta.contains("params") || !meta["params"].is_object()) {
    throw UserError(file.string() + ": no 'params' object (not the metadata of a gso run)");
  }
  const json& p = meta["params"];
  TraceTiming timing;
  timing.control_dt = number(p, "physics.dt", file, "params") * number(p, "physics.control_interval", file, "params");
  timing.trace_every = static_cast<long long>(number(p, "output.trace_every", file, "params"));
  if (!(timing.control_dt > 0.0) || timing.trace_every < 1) {
    throw UserError(fmt::format("{}: params give a trace row every {} control steps of {} s", file.string(),
                                timing.trace_every, timing.control_dt));
  }
  return timing;
}

BarrelTrace readBarrelTrace(const std::string& trace_csv) {
  // phi_residual is inf while C is zero; nan is kept too and left out of the median. Every other value is finite
  // and the time increases (store::readTrace, as every figure reads a trace).
  using namespace run::column;
  store::TraceRequest request;
  request.time_column = kTime;
  request.columns = {kPhi, kPhiResidual};
  for (const char* n : kOmega) request.columns.emplace_back(n);
  for (const char* n : kQuaternion) request.columns.emplace_back(n);
  request.may_be_non_finite = {kPhiResidual};
  auto c = store::readTrace(trace_csv, request);
  BarrelTrace b;
  b.t = std::move(c[kTime]);
  b.omega_x = std::move(c[kOmega[0]]);
  b.omega_y = std::move(c[kOmega[1]]);
  b.omega_z = std::move(c[kOmega[2]]);
  b.quat_w = std::move(c[kQuaternion[0]]);
  b.quat_x = std::move(c[kQuaternion[1]]);
  b.quat_y = std::move(c[kQuaternion[2]]);
  b.quat_z = std::move(c[kQuaternion[3]]);
  b.phi = std::move(c[kPhi]);
  b.phi_residual = std::move(c[kPhiResidual]);
  return b;
}

std::vector<double> barrelRollRate(const BarrelTrace& b) {
  std::vector<double> roll(b.t.size());
  for (size_t i = 0; i < roll.size(); ++i) {
    const double w = b.quat_w[i], x = b.quat_x[i], y = b.quat_y[i], z = b.quat_z[i];
    // The third column of the rotation matrix of the unit quaternion (w, x, y, z).
    const double ax = 2 * (x * z + w * y), ay = 2 * (y * z - w * x), az = 1 - 2 * (x * x + y * y);
    roll[i] = b.omega_x[i] * ax + b.omega_y[i] * ay + b.omega_z[i] * az;
  }
  return roll;
}

std::vector<double> runningMean(const std::vector<double>& v, size_t half) {
  const size_t n = v.size();
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i >= half ? i - half : 0, b = std::min(n - 1, i + half);
    double s = 0;
    for (size_t k = a; k <= b; ++k) s += v[k];
    out[i] = s / static_cast<double>(b - a + 1);
  }
  return out;
}

std::vector<double> velocityReversals(const std::vector<double>& t, const std::vector<double>& roll_smooth,
                                      const BarrelRule& rule) {
  std::vector<double> times;
  double last_sign_time = 0.0;
  int last_sign = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (std::abs(roll_smooth[i]) < rule.min_roll_rate) continue;
    const int sign = roll_smooth[i] > 0 ? 1 : -1;
    if (last_sign != 0 && sign != last_sign && t[i] - last_sign_time < rule.max_gap_s) times.push_back(t[i]);
    last_sign = sign;
    last_sign_time = t[i];
  }
  return times;
}

std::vector<RollingPhase> rollingPhases(const std::vector<double>& t, const std::vector<double>& roll_smooth,
                                        const BarrelRule& rule) {
  std::vector<RollingPhase> phases;
  size_t i = 0;
  while (i < t.size()) {
    const int sign = roll_smooth[i] >= rule.sustained_rate ? 1 : roll_smooth[i] <= -rule.sustained_rate ? -1 : 0;
    if (sign == 0) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < t.size() && sign * roll_smooth[j + 1] >= rule.sustained_rate) ++j;
    if (t[j] - t[i] >= rule.sustained_hold_s) phases.push_back({t[i], t[j], sign});
    i = j + 1;
  }
  return phases;
}

std::vector<double> sustainedReversals(const std::vector<double>& t, const std::vector<double>& roll_smooth,
                                       const std::vector<RollingPhase>& phases, const BarrelRule& rule) {
  std::vector<double> times;
  for (size_t k = 0; k + 1 < phases.size(); ++k) {
    const RollingPhase &a = phases[k], &b = phases[k + 1];
    if (a.sign == b.sign || b.start_s - a.end_s > rule.sustained_gap_s) continue;
    const size_t from = static_cast<size_t>(std::lower_bound(t.begin(), t.end(), a.end_s) - t.begin());
    for (size_t i = from; i < t.size() && t[i] <= b.start_s; ++i) {
      if (b.sign * roll_smooth[i] > 0) {
        times.push_back(t[i]);
        break;
      }
    }
  }
  return times;
}

BarrelAnalysis analyseBarrel(const BarrelTrace& b, const TraceTiming& timing, const BarrelRule& rule) {
  const std::vector<double>& t = b.t;
  const size_t n = t.size();
  if (n == 0) throw UserError("the Barrel's trace has no rows");
  BarrelAnalysis a;
  a.timing = timing;
  a.smoothing_half_rows = static_cast<size_t>(std::lround(0.5 * rule.smoothing_s / timing.rowInterval()));
  a.roll_smooth = runningMean(barrelRollRate(b), a.smoothing_half_rows);
  a.reversal_times = velocityReversals(t, a.roll_smooth, rule);
  for (const double r : a.reversal_times) {
    if (r <= rule.counting_s) ++a.reversals_counted;
    if (a.first_reversal_s < 0 && r > rule.lead_s) a.first_reversal_s = r;
  }
  const double t_end = t[n - 1];
  a.phases = rollingPhases(t, a.roll_smooth, rule);
  if (!a.phases.empty()) a.first_sustained_rolling_s = a.phases.front().start_s;
  a.sustained_reversal_times = sustainedReversals(t, a.roll_smooth, a.phases, rule);
  a.sustained_reversal_rate =
      t_end > 0 ? static_cast<double>(a.sustained_reversal_times.size()) * store::kReversalRatePeriod / t_end : 0.0;
  if (a.sustained_reversal_times.size() >= 3) {
    std::vector<double> intervals;
    for (size_t k = 1; k < a.sustained_reversal_times.size(); ++k) {
      intervals.push_back(a.sustained_reversal_times[k] - a.sustained_reversal_times[k - 1]);
    }
    const store::SampleStats st = store::describe(intervals);
    a.reversal_interval_cv = st.std / st.mean;
  }
  if (!a.sustained_reversal_times.empty()) {
    const double r = a.sustained_reversal_times.front();
    a.window_start_s = std::max(0.0, std::min(r - 0.5 * rule.window_s, t_end - rule.window_s));
    a.window_rule = fmt::format(
        "centred on the first sustained reversal ({:.0f} s): |roll rate| >= {} rad/s for {} s in one direction, "
        "then in the other within {} s",
        r, rule.sustained_rate, rule.sustained_hold_s, rule.sustained_gap_s);
  } else if (a.first_reversal_s > 0) {
    a.window_start_s = std::max(0.0, a.first_reversal_s - rule.lead_s);
    a.window_rule = fmt::format(
        "no sustained reversal: from {} s before the first sign change of the roll rate "
        "beyond {} rad/s",
        rule.lead_s, rule.min_roll_rate);
  } else {
    a.window_start_s = std::max(0.0, std::min(rule.fallback_start_s, t_end - rule.window_s));
    a.window_rule = "no reversal at all: the paper's span";
  }
  a.window_end_s = std::min(t_end, a.window_start_s + rule.window_s);
  a.window_holds_sustained_reversal =
      std::any_of(a.sustained_reversal_times.begin(), a.sustained_reversal_times.end(),
                  [&](double r) { return r >= a.window_start_s && r <= a.window_end_s; });

  double phi_min = INFINITY, phi_max = -INFINITY;
  std::vector<double> residual;
  for (size_t i = 0; i < n && t[i] <= rule.counting_s; ++i) {
    phi_min = std::min(phi_min, b.phi[i]);
    phi_max = std::max(phi_max, b.phi[i]);
    if (!std::isnan(b.phi_residual[i])) residual.push_back(b.phi_residual[i]);
  }
  a.phi_range = phi_max >= phi_min ? phi_max - phi_min : 0.0;
  a.phi_full_turn = a.phi_range >= 2 * M_PI;
  a.residual_median = store::median(std::move(residual));  // NaN when C never had a rotational part
  return a;
}

BarrelAnalysis analyseBarrelRun(const std::string& run_dir, const BarrelRule& rule) {
  const TraceTiming timing = readTraceTiming(run_dir);
  const std::string file = (fs::path(run_dir) / store::kTraceFile).string();
  const BarrelTrace trace = readBarrelTrace(file);
  if (trace.t.empty()) throw UserError(file + ": no rows");
  if (trace.t.size() >= 2) {
    const double spacing = trace.t[1] - trace.t[0], expected = timing.rowInterval();
    if (std::abs(spacing - expected) > 1e-6 * expected) {
      throw UserError(
          fmt::format("{}: rows are {} s apart, but meta.json's params give {} s (physics.dt x "
                      "physics.control_interval x output.trace_every)",
                      file, spacing, expected));
    }
  }
  return analyseBarrel(trace, timing, rule);
}

GroupRuns collectGroup(const std::string& batch_dir) {
  const fs::path dir(batch_dir);
  const store::BatchSummary summary = store::BatchSummary::read(dir);
  GroupRuns g;
  g.runs = summary.runs;
  g.failures = summary.failures;
  for (long long i = 0; i < g.runs; ++i) {
    const fs::path meta_file = dir / store::runDirName(i, g.runs) / store::RunRecord::kCompleteFile;
    if (!fs::exists(meta_file)) {
      ++g.missing;
      continue;
    }
    const store::RunRecord r = store::RunRecord::read(meta_file);
    if (r.status != store::RunStatus::Complete) continue;
    g.mean_speed.push_back(r.summary.mean_speed);
    g.std_speed.push_back(r.summary.std_speed);
    g.mean_abs_omega_z.push_back(r.summary.mean_abs_omega_z);
    g.std_abs_omega_z.push_back(r.summary.std_abs_omega_z);
    g.spin_fraction.push_back(r.summary.spin_fraction.value_or(std::nan("")));
    g.index.push_back(i);
    g.seed.push_back(r.seed);
  }
  return g;
}

const std::vector<double>& runMeans(const GroupRuns& g, Metric m) {
  GSO_CHECK(m == Metric::MeanSpeed || m == Metric::MeanAbsOmegaZ, "a group compares |v| or |omega_z|");
  return m == Metric::MeanSpeed ? g.mean_speed : g.mean_abs_omega_z;
}

const std::vector<double>& runStds(const GroupRuns& g, Metric m) {
  GSO_CHECK(m == Metric::MeanSpeed || m == Metric::MeanAbsOmegaZ, "a group compares |v| or |omega_z|");
  return m == Metric::MeanSpeed ? g.std_speed : g.std_abs_omega_z;
}

long long typicalRun(const GroupRuns& g, Metric m) {
  const std::vector<double>& v = runMeans(g, m);
  if (v.empty()) return -1;
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  return g.index[order[order.size() / 2]];
}

GroupComparison compareGroups(const GroupRuns& guided, const GroupRuns& unguided, Metric m, double min_ratio,
                              double max_p) {
  GroupComparison c;
  c.guided = runMeans(guided, m);
  c.unguided = runMeans(unguided, m);
  c.stats = store::compare(c.guided, c.unguided);
  c.pass = c.stats.ratio >= min_ratio && c.stats.p < max_p;
  return c;
}

namespace {

store::GroupStatistics groupStatistics(const store::SampleStats& st, const std::vector<double>& runs,
                                       const GroupRuns& group) {
  return {st.n, st.mean, st.std, runs, store::describe(group.spin_fraction).mean};
}

}  // namespace

store::ClaimResult checkClaim(const SphereClaim& claim, const GroupRuns& guided, const GroupRuns& unguided) {
  const GroupComparison g = compareGroups(guided, unguided, claim.metric, claim.min_ratio, claim.max_p);
  const store::Comparison& c = g.stats;
  store::ClaimResult r;
  r.guided = groupStatistics(c.a, g.guided, guided);
  r.unguided = groupStatistics(c.b, g.unguided, unguided);
  r.ratio = c.ratio;
  r.welch_t = c.t;
  r.welch_df = c.df;
  r.p_value = c.p;
  r.hedges_g = c.hedges_g;
  r.hedges_g_ci95 = {c.g_low, c.g_high};
  r.pass = g.pass;
  r.metric = claim.metric_text;
  r.claim = claim.claim;
  r.paper_ratio = claim.paper_ratio;
  r.paper_spinning = claim.paper_spinning;
  r.min_ratio = claim.min_ratio;
  r.max_p = claim.max_p;
  return r;
}

}  // namespace gso::paper
