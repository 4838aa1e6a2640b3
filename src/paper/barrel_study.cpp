#include "paper/barrel_study.h"

#include <cmath>
#include <filesystem>
#include <iterator>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "campaign/sweep.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "paper/analysis.h"
#include "store/json_file.h"
#include "store/metrics.h"
#include "store/records.h"
#include "store/run_dirs.h"

namespace gso::paper {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A run's value of one of the Barrel's measures; `duration` stands for a first sustained rolling that never came
// (censored).
double measure(const BarrelAnalysis& a, store::Metric m, double duration) {
  switch (m) {
    case store::Metric::FirstSustainedRolling:
      return a.first_sustained_rolling_s >= 0 ? a.first_sustained_rolling_s : duration;
    case store::Metric::SustainedReversalRate:
      return a.sustained_reversal_rate;
    case store::Metric::PhiResidualMedian:
      return a.residual_median;
    case store::Metric::PhiRange:
      return a.phi_range;
    case store::Metric::ReversalIntervalCv:
      return a.reversal_interval_cv;
    default:
      break;
  }
  GSO_CHECK(false, "a measure of the Barrel");
  return 0.0;
}

}  // namespace

long long writeBarrelStudyTables(const std::string& dir) {
  // An incomplete sweep is refused as gso merge refuses it (exit 3, the missing runs named), not analysed in part.
  const campaign::SweepOptions o = campaign::readSweepRecord(dir);
  campaign::requireCompleteSweep(o);
  const std::vector<store::SweepCell> cells = campaign::sweepCells(o.grid);
  const std::vector<store::Metric>& metrics = store::barrelMetrics();
  fmt::memory_buffer runs, stats;
  auto r = std::back_inserter(runs);
  auto c = std::back_inserter(stats);
  std::string keys;
  for (const store::GridAxis& a : o.grid) keys += a.key + ",";
  fmt::format_to(r, "{}run,seed", keys);
  for (const store::Metric m : metrics) fmt::format_to(r, ",{}", store::metricName(m));
  fmt::format_to(r, "\n");
  fmt::format_to(c, "{}metric,n,mean,std\n", keys);
  long long analysed = 0;
  for (const store::SweepCell& cell : cells) {
    std::string prefix;
    for (const store::GridAxis& a : o.grid) prefix += cell.values.at(a.key) + ",";
    std::vector<std::vector<double>> columns(metrics.size());
    for (long long i = 0; i < o.runs; ++i) {
      const fs::path run = fs::path(dir) / cell.dir / store::runDirName(i, o.runs);
      // Every run passed the record check just above (requireCompleteSweep): complete, or diverged with no meta.json.
      if (!fs::exists(run / store::RunRecord::kCompleteFile)) continue;
      const BarrelAnalysis a = analyseBarrelRun(run.string());
      const double duration = a.roll_smooth.empty() ? 0.0 : a.timing.rowInterval() * (a.roll_smooth.size() - 1);
      fmt::format_to(r, "{}{},{}", prefix, i, o.seed0 + i);
      for (size_t k = 0; k < metrics.size(); ++k) {
        const double v = measure(a, metrics[k], duration);
        fmt::format_to(r, ",{}", std::isfinite(v) ? fmt::format("{}", v) : "");
        if (std::isfinite(v)) columns[k].push_back(v);
      }
      fmt::format_to(r, "\n");
      ++analysed;
    }
    for (size_t k = 0; k < columns.size(); ++k) {
      const store::Statistic st = store::Statistic::of(columns[k]);
      fmt::format_to(c, "{}{},{},{},{}\n", prefix, store::metricName(metrics[k]), st.n,
                     st.mean ? fmt::format("{}", *st.mean) : "", st.std ? fmt::format("{}", *st.std) : "");
    }
  }
  writeFileAtomically((fs::path(dir) / "barrel_runs.csv").string(), fmt::to_string(runs));
  writeFileAtomically((fs::path(dir) / "barrel_cells.csv").string(), fmt::to_string(stats));
  return analysed;
}

}  // namespace gso::paper
