// The summary.json of `gso reproduce` (format gso-reproduce-2), typed: what the paper module measured and
// checked, which its report states. Written and read only through this record, so a field the report reads is a
// field reproduce wrote (a compile error otherwise), and a damaged file is refused with its field named. A number
// that is not finite (a p-value of two identical groups) is written as null, as JSON has no NaN, and read back as
// NaN.
#pragma once

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "store/records.h"

namespace gso::store {

// One group of a comparison: the run means compared, and their statistics.
struct GroupStatistics {
  long long n = 0;
  double mean = 0.0, std = 0.0;
  std::vector<double> runs;
  // The mean over the runs of Metric::SpinFraction (the fraction of time spinning); NaN when a run lacks it.
  double spin_fraction = std::nan("");
};

// A claim of the paper (Figs. 3 and 4), checked: summary.json's "fig3" and "fig4".
struct ClaimResult {
  GroupStatistics guided, unguided;
  double ratio = 0.0, welch_t = 0.0, welch_df = 0.0, p_value = 0.0, hedges_g = 0.0;
  std::array<double, 2> hedges_g_ci95{};
  bool pass = false;
  std::string metric;          // what was compared, in words: "mean speed |v| [m/s] per run"
  std::string claim;           // the paper's claim, in the report's words
  std::string paper_ratio;     // what the paper says of the ratio
  std::string paper_spinning;  // what the paper says of the time spent spinning
  double min_ratio = 0.0;      // the criterion checked: ratio >= min_ratio and p < max_p
  double max_p = 0.0;
};

// The Barrel's sweep (Fig. 2): summary.json's "fig2".
struct BarrelResult {
  std::array<double, 2> window_s{};  // [s] the figure's window
  std::string window_rule;
  bool window_holds_sustained_reversal = false;
  double first_sustained_rolling_s = -1.0;  // -1: none
  std::vector<double> sustained_reversals_s;
  double sustained_reversal_rate = 0.0;  // Metric::SustainedReversalRate
  double first_reversal_s = -1.0;
  // Measured from 0 to counting_s (BarrelRule::counting_s):
  double counting_s = 0.0;
  long long velocity_reversals = 0;
  double phi_range = 0.0;  // [rad] Metric::PhiRange
  bool phi_full_turn = false;
  double phi_residual_median = 0.0;  // Metric::PhiResidualMedian
};

// A row of the report's table of every run.
struct RunRow {
  long long run = 0, seed = 0;
  double mean_speed = 0.0, mean_abs_omega_z = 0.0;
  std::string meta;  // the run's meta.json, relative to the reproduction's directory
};

struct VideoEntry {
  std::string file;     // relative to the reproduction's directory
  std::string run_dir;  // the run it films
  std::array<double, 2> window_s{};
  std::string what;
};

struct PaperSummary {
  static constexpr const char* kFormat = "gso-reproduce-2";  // 2: the Barrel's measures by the metric table
  static constexpr const char* kFile = "summary.json";
  Program program;
  std::string command;
  struct Scale {
    long long runs = 0;
    double duration_s = 0.0, barrel_duration_s = 0.0;
    bool quick = false;
  } scale;
  std::vector<std::string> scenes;
  std::vector<RunFailure> failures;
  std::map<std::string, ClaimResult> claims;  // by the claim's key: "fig3", "fig4"
  BarrelResult fig2;
  std::map<std::string, std::vector<RunRow>> runs;  // by group directory
  std::map<std::string, VideoEntry> videos;         // by clip name

  Json toJson() const;
  // `claim_keys`: the claims the file must hold (the paper module's table of experiments).
  static PaperSummary fromJson(const Json& j, const std::filesystem::path& file,
                               const std::vector<std::string>& claim_keys);
};

}  // namespace gso::store
