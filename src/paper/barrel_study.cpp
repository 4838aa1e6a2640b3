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
#include "paper/analysis.h"
#include "store/json_file.h"
#include "store/run_dirs.h"
#include "store/stats.h"

namespace gso::paper {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string>& barrelMetrics() {
  static const std::vector<std::string> metrics{"first_sustained_rolling_s", "sustained_reversals_per_10min",
                                                "residual_median_10min", "phi_range_10min_rad", "reversal_interval_cv"};
  return metrics;
}

long long writeBarrelStudyTables(const std::string& dir) {
  const campaign::SweepOptions o = campaign::readSweepRecord(dir);
  const std::vector<campaign::SweepCell> cells = campaign::sweepCells(o.grid);
  fmt::memory_buffer runs, stats;
  auto r = std::back_inserter(runs);
  auto c = std::back_inserter(stats);
  std::string keys;
  for (const campaign::GridAxis& a : o.grid) keys += a.key + ",";
  fmt::format_to(r, "{}run,seed,{}\n", keys, fmt::join(barrelMetrics(), ","));
  fmt::format_to(c, "{}metric,n,mean,std\n", keys);
  long long analysed = 0;
  for (const campaign::SweepCell& cell : cells) {
    std::string prefix;
    for (const campaign::GridAxis& a : o.grid) prefix += cell.values.at(a.key) + ",";
    std::vector<std::vector<double>> columns(barrelMetrics().size());
    for (long long i = 0; i < o.runs; ++i) {
      const fs::path run = fs::path(dir) / cell.dir / store::runDirName(i, o.runs);
      const std::optional<json> meta = store::readJsonFileIfValid(run / "meta.json");
      if (!meta || meta->value("status", "") != "complete") continue;
      const BarrelAnalysis a = analyseBarrelRun(run.string());
      const double duration = a.roll_smooth.empty() ? 0.0 : a.timing.rowInterval() * (a.roll_smooth.size() - 1);
      const double values[] = {a.first_sustained_rolling_s >= 0 ? a.first_sustained_rolling_s : duration,
                               a.sustained_reversals_per_10min, a.residual_median, a.phi_range, a.reversal_interval_cv};
      fmt::format_to(r, "{}{},{}", prefix, i, o.seed0 + i);
      for (size_t k = 0; k < std::size(values); ++k) {
        fmt::format_to(r, ",{}", std::isfinite(values[k]) ? fmt::format("{}", values[k]) : "");
        if (std::isfinite(values[k])) columns[k].push_back(values[k]);
      }
      fmt::format_to(r, "\n");
      ++analysed;
    }
    for (size_t k = 0; k < columns.size(); ++k) {
      const store::SampleStats st = store::describe(columns[k]);
      fmt::format_to(c, "{}{},{},{},{}\n", prefix, barrelMetrics()[k], st.n, st.n > 0 ? fmt::format("{}", st.mean) : "",
                     st.n > 1 ? fmt::format("{}", st.std) : "");
    }
  }
  writeFileAtomically((fs::path(dir) / "barrel_runs.csv").string(), fmt::to_string(runs));
  writeFileAtomically((fs::path(dir) / "barrel_cells.csv").string(), fmt::to_string(stats));
  return analysed;
}

}  // namespace gso::paper
