// Measures of recorded runs for the paper's figures: the Barrel's velocity reversals and sweep of C (Fig. 2)
// and the comparison of a guided with an unguided group of Sphere runs (Figs. 3 and 4). Everything is
// computed from run directories alone: trace.csv, meta.json and a batch's summary.json.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "store/paper_record.h"
#include "store/records.h"
#include "store/stats.h"

namespace gso::paper {

// How far apart a run's trace rows are, from the params in its meta.json.
struct TraceTiming {
  double control_dt = 0.02;   // [s] physics.dt * physics.control_interval
  long long trace_every = 1;  // control steps per trace row (output.trace_every)
  double rowInterval() const { return control_dt * static_cast<double>(trace_every); }  // [s]
};
// Throws UserError naming the file and the key when meta.json or one of the three params is missing.
TraceTiming readTraceTiming(const std::string& run_dir);

// The rule that finds the Barrel's velocity reversals, and the spans the figure and the report use.
struct BarrelRule {
  double smoothing_s = 1.0;       // [s] span of the running mean of the roll rate
  double min_roll_rate = 1.0;     // [rad/s] the smoothed rate shows a direction beyond this magnitude
  double max_gap_s = 30.0;        // [s] a reversal shows both directions within this time
  double counting_s = 600.0;      // [s] reversals, phi range and residual are measured from 0 to this time
  double lead_s = 30.0;           // [s] the figure's window starts this long before the first reversal after it
  double window_s = 60.0;         // [s] length of the figure's window
  double fallback_start_s = 100;  // [s] window start without a reversal: the paper's 100-160 s
  // Sustained rolling: the smoothed roll rate beyond sustained_rate in one direction for at least
  // sustained_hold_s. A sustained reversal: two such phases in opposite directions, the second starting
  // within sustained_gap_s of the first's end (the paper's "decreases to zero and increases again with
  // inverted sign"). The figure's window is centred on the first one.
  double sustained_rate = 2.0;     // [rad/s]
  double sustained_hold_s = 10.0;  // [s]
  double sustained_gap_s = 60.0;   // [s]
};

// A span of sustained rolling in one direction.
struct RollingPhase {
  double start_s = 0, end_s = 0;  // first and last row beyond the rate
  int sign = 0;                   // +1 or -1
};
// The phases of sustained rolling, in time order.
std::vector<RollingPhase> rollingPhases(const std::vector<double>& t, const std::vector<double>& roll_smooth,
                                        const BarrelRule& rule);
// The times [s] of the sustained reversals: the first row after one phase where the smoothed roll rate has the
// sign of the next, opposite phase.
std::vector<double> sustainedReversals(const std::vector<double>& t, const std::vector<double>& roll_smooth,
                                       const std::vector<RollingPhase>& phases, const BarrelRule& rule);

// The columns of a Barrel trace the analysis reads.
struct BarrelTrace {
  std::vector<double> t, omega_x, omega_y, omega_z, quat_w, quat_x, quat_y, quat_z, phi, phi_residual;
};
BarrelTrace readBarrelTrace(const std::string& trace_csv);

// Roll rate about the barrel's own axis: omega . (body z in world), per row [rad/s].
std::vector<double> barrelRollRate(const BarrelTrace& trace);
// Centred running mean over 2 half + 1 rows, over fewer rows at the ends.
std::vector<double> runningMean(const std::vector<double>& v, size_t half);
// Times [s] at which the smoothed roll rate changes sign, having exceeded min_roll_rate in magnitude on both
// sides less than max_gap_s apart.
std::vector<double> velocityReversals(const std::vector<double>& t, const std::vector<double>& roll_smooth,
                                      const BarrelRule& rule);

struct BarrelAnalysis {
  TraceTiming timing;
  size_t smoothing_half_rows = 0;                   // the running mean's half width in rows, from smoothing_s
  std::vector<double> roll_smooth;                  // [rad/s] per trace row
  std::vector<double> reversal_times;               // [s] all reversals of the run
  int reversals_counted = 0;                        // reversals up to counting_s
  double first_reversal_s = -1.0;                   // the first reversal after lead_s; -1: none
  double window_start_s = 0.0, window_end_s = 0.0;  // of the figure
  double phi_range = 0.0;                           // [rad] max - min of the unwrapped phi up to counting_s
  bool phi_full_turn = false;                       // phi_range >= 2 pi
  double residual_median = 0.0;                     // median of phi_residual up to counting_s, nan left out (NaN: none)
  std::vector<RollingPhase> phases;                 // sustained rolling over the whole run
  double first_sustained_rolling_s = -1.0;          // start of the first phase; -1: none
  std::vector<double> sustained_reversal_times;     // [s] over the whole run
  double sustained_reversal_rate = 0.0;             // per store::kReversalRatePeriod, over the whole run
  double reversal_interval_cv = NAN;                // std / mean of the intervals between sustained reversals
                                                    // (how regularly the sweep repeats); NaN below 3
  std::string window_rule;                          // how the figure's window was chosen, for the caption
  bool window_holds_sustained_reversal = false;     // a sustained reversal lies in [window_start_s, window_end_s]
};
// Throws UserError for a trace without rows.
BarrelAnalysis analyseBarrel(const BarrelTrace& trace, const TraceTiming& timing, const BarrelRule& rule = {});
// The same from a run directory; also refuses a trace whose rows are not the meta.json's row interval apart.
BarrelAnalysis analyseBarrelRun(const std::string& run_dir, const BarrelRule& rule = {});

using store::RunFailure;

// The meta.json summaries of a finished batch's complete runs, in run order; failed runs are listed apart.
struct GroupRuns {
  long long runs = 0;            // of the batch (names its run directories)
  std::vector<long long> index;  // run index of each complete run
  std::vector<long long> seed;   // its seed, from its meta.json
  std::vector<double> mean_speed, std_speed, mean_abs_omega_z, std_abs_omega_z;
  std::vector<double> spin_fraction;  // NaN for a run of a gso before it was measured
  std::vector<RunFailure> failures;
  long long missing = 0;  // runs without a meta.json (neither complete nor failed)
};
// Reads the batch's summary.json and each complete run's meta.json through their records (store/records.h);
// throws UserError naming the file and the field when one is missing or malformed.
GroupRuns collectGroup(const std::string& batch_dir);

using store::Metric;
// The per-run means (MeanSpeed, MeanAbsOmegaZ) and their standard deviations over the run.
const std::vector<double>& runMeans(const GroupRuns& g, Metric m);
const std::vector<double>& runStds(const GroupRuns& g, Metric m);
// The run with the median run mean (the upper one of an even count); -1 for an empty group.
long long typicalRun(const GroupRuns& g, Metric m);

struct GroupComparison {
  store::Comparison stats;               // a: guided, b: unguided
  std::vector<double> guided, unguided;  // the run means compared
  bool pass = false;                     // ratio >= min_ratio and p < max_p
};
GroupComparison compareGroups(const GroupRuns& guided, const GroupRuns& unguided, Metric m, double min_ratio,
                              double max_p);

struct SphereClaim;  // experiments.h
// The claim checked on its groups by its criterion, with the claim and the criterion as summary.json records them
// (store::ClaimResult): the one place where the table of experiments becomes a result, so the check and the
// report it feeds use the same criterion.
store::ClaimResult checkClaim(const SphereClaim& claim, const GroupRuns& guided, const GroupRuns& unguided);

}  // namespace gso::paper
