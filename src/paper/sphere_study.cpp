#include "paper/sphere_study.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "store/json_file.h"
#include "store/records.h"
#include "store/run_dirs.h"
#include "store/stats.h"

namespace gso::paper {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// What the study reads of one run's summary (run.cpp).
struct RunMeasures {
  long long seed = 0;
  double mean_speed = 0.0;        // [m/s]
  double mean_abs_omega_z = 0.0;  // [rad/s]
  double slip_fraction = 0.0;
  double airborne_fraction = 0.0;
  double mean_slip_power = 0.0;  // [W]
  double spin_fraction = 0.0;
  double simulated_time = 0.0;   // [s]
  double first_rolling_s = 0.0;  // the run's duration when it never rolls
  bool rolled = false;
};

struct Group {
  std::string name;
  double scale = 0.0;  // reward.scale of the batch's scene
  double offset = 0.0;
  bool squash = false;
  std::vector<RunMeasures> runs;
};

Group readGroup(const fs::path& batch_dir) {
  const long long runs = store::BatchSummary::read(batch_dir).runs;
  const store::BatchRecord record = store::BatchRecord::read(batch_dir);
  Group g;
  g.name = batch_dir.filename().string();
  if (const json* r = store::findPath(record.params, "reward")) {
    g.scale = r->value("scale", 0.0);
    g.offset = r->value("offset", 0.0);
    g.squash = r->value("squash", false);
  }
  for (long long i = 0; i < runs; ++i) {
    const fs::path run_dir = batch_dir / store::runDirName(i, runs);
    const fs::path meta_file = run_dir / store::RunRecord::kCompleteFile;
    const store::RunCheck check = store::checkRunFiles(run_dir);
    if (check.state != store::RunCheck::State::Complete) {
      throw UserError(fmt::format("'{}': the run is not complete ({}): rerun bench/sphere-study, which resumes",
                                  run_dir.string(),
                                  check.state == store::RunCheck::State::Failed ? "it diverged" : check.reason));
    }
    const store::RunRecord& meta = *check.record;
    const store::RunSummary& s = meta.summary;
    if (!s.slip_fraction || !s.airborne_fraction || !s.mean_slip_power || !s.spin_fraction) {
      throw UserError(
          fmt::format("'{}': the run's summary lacks slip_fraction, airborne_fraction, mean_slip_power or "
                      "spin_fraction: it was run by an older gso; run it again",
                      meta_file.string()));
    }
    RunMeasures m;
    m.seed = meta.seed;
    m.mean_speed = s.mean_speed;
    m.mean_abs_omega_z = s.mean_abs_omega_z;
    m.slip_fraction = *s.slip_fraction;
    m.airborne_fraction = *s.airborne_fraction;
    m.mean_slip_power = *s.mean_slip_power;
    m.spin_fraction = *s.spin_fraction;
    m.simulated_time = s.simulated_time;
    m.rolled = s.first_rolling_s.has_value();
    m.first_rolling_s = s.first_rolling_s.value_or(s.simulated_time);
    g.runs.push_back(m);
  }
  return g;
}

std::vector<double> column(const Group& g, double RunMeasures::*field) {
  std::vector<double> v;
  for (const RunMeasures& r : g.runs) v.push_back(r.*field);
  return v;
}

std::string number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }

// A guided group's target: mean |v| for speed_*, mean |w_z| for spin_*; nullptr for the unguided ones.
double RunMeasures::*target(const std::string& group) {
  if (group.rfind("speed_", 0) == 0) return &RunMeasures::mean_speed;
  if (group.rfind("spin_", 0) == 0) return &RunMeasures::mean_abs_omega_z;
  return nullptr;
}

}  // namespace

long long writeSphereStudyTables(const std::string& dir) {
  if (!fs::is_directory(dir)) throw UserError(fmt::format("'{}': not a directory (the Sphere study's output)", dir));
  std::vector<fs::path> cells;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_directory()) cells.push_back(e.path());
  }
  std::sort(cells.begin(), cells.end());
  if (cells.empty()) throw UserError(fmt::format("'{}': no cells (bench/sphere-study writes one directory each)", dir));

  fmt::memory_buffer runs_csv, cells_csv;
  auto r = std::back_inserter(runs_csv);
  auto c = std::back_inserter(cells_csv);
  fmt::format_to(r,
                 "cell,group,seed,mean_speed,mean_abs_omega_z,slip_fraction,airborne_fraction,mean_slip_power,"
                 "spin_fraction,first_rolling_s\n");
  fmt::format_to(
      c,
      "cell,group,n,duration_s,reward_scale,reward_offset,reward_squash,mean_speed,std_speed,mean_abs_omega_z,"
      "std_abs_omega_z,ratio,p,hedges_g,g_low,g_high,slip_fraction,airborne_fraction,mean_slip_power,"
      "spin_fraction,first_rolling_median_s,never_rolling\n");
  long long read = 0;
  for (const fs::path& cell : cells) {
    const std::string name = cell.filename().string();
    if (!fs::is_directory(cell / "unguided")) {
      throw UserError(fmt::format("'{}': the cell has no 'unguided' group", cell.string()));
    }
    std::vector<fs::path> batches;
    for (const fs::directory_entry& e : fs::directory_iterator(cell)) {
      if (e.is_directory()) batches.push_back(e.path());
    }
    std::sort(batches.begin(), batches.end());
    std::vector<Group> groups;
    for (const fs::path& b : batches) groups.push_back(readGroup(b));
    const auto unguided =
        std::find_if(groups.begin(), groups.end(), [](const Group& g) { return g.name == "unguided"; });
    for (const Group& g : groups) {
      for (const RunMeasures& m : g.runs) {
        fmt::format_to(r, "{},{},{},{},{},{},{},{},{},{}\n", name, g.name, m.seed, m.mean_speed, m.mean_abs_omega_z,
                       m.slip_fraction, m.airborne_fraction, m.mean_slip_power, m.spin_fraction,
                       m.rolled ? fmt::format("{}", m.first_rolling_s) : "");
        ++read;
      }
      const store::SampleStats v = store::describe(column(g, &RunMeasures::mean_speed));
      const store::SampleStats w = store::describe(column(g, &RunMeasures::mean_abs_omega_z));
      std::string compared = ",,,,";
      if (double RunMeasures::*t = target(g.name)) {
        const store::Comparison k = store::compare(column(g, t), column(*unguided, t));
        compared = fmt::format("{},{},{},{},{}", number(k.ratio), number(k.p), number(k.hedges_g), number(k.g_low),
                               number(k.g_high));
      }
      const long long never =
          std::count_if(g.runs.begin(), g.runs.end(), [](const RunMeasures& m) { return !m.rolled; });
      fmt::format_to(c, "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", name, g.name, v.n,
                     number(store::describe(column(g, &RunMeasures::simulated_time)).mean), g.scale, g.offset, g.squash,
                     number(v.mean), number(v.std), number(w.mean), number(w.std), compared,
                     number(store::describe(column(g, &RunMeasures::slip_fraction)).mean),
                     number(store::describe(column(g, &RunMeasures::airborne_fraction)).mean),
                     number(store::describe(column(g, &RunMeasures::mean_slip_power)).mean),
                     number(store::describe(column(g, &RunMeasures::spin_fraction)).mean),
                     number(store::median(column(g, &RunMeasures::first_rolling_s))), never);
    }
  }
  writeFileAtomically((fs::path(dir) / "sphere_runs.csv").string(), fmt::to_string(runs_csv));
  writeFileAtomically((fs::path(dir) / "sphere_cells.csv").string(), fmt::to_string(cells_csv));
  return read;
}

}  // namespace gso::paper
