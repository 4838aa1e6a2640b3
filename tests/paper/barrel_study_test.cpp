#include "paper/barrel_study.h"

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "campaign/batch.h"
#include "campaign/sweep.h"
#include "paper/analysis.h"
#include "store/records.h"
#include "support/test_files.h"

namespace gso::paper {
namespace {

namespace fs = std::filesystem;
using campaign::parseGridAxis;
using campaign::runSweep;
using campaign::SweepOptions;
using testing_support::readFile;
using testing_support::writeScene;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// A Barrel sweep over c_init = 1, 0.5 of 2 runs each and `duration`, run into d/out.
campaign::SweepOptions barrelSweep(const fs::path& d, const std::string& duration) {
  campaign::SweepOptions o;
  o.scene_file = writeScene(d,
                            "robot: {type: barrel, range: 0.3, shell_mass: 1}\n"
                            "controller: {type: homeokinetic, model_s: none}\n"
                            "duration: " +
                                duration + "\n");
  o.grid = {campaign::parseGridAxis("controller.c_init=1,0.5")};
  o.runs = 2;
  o.out_dir = (d / "out").string();
  campaign::runSweep(o);
  return o;
}

// gso analyse barrel on a real (short) Barrel sweep: one row per run with the analysis's own numbers, and
// cells.csv's layout for the cells, which gso figure sweep reads.
TEST(Sweep, BarrelTablesHoldEachRunsMeasuresAndTheCellsStatistics) {
  const fs::path d = testing_support::freshDir("gso_barrel_study_", "barrel");
  const campaign::SweepOptions o = barrelSweep(d, "30s");
  EXPECT_EQ(writeBarrelStudyTables(o.out_dir), 4);
  const auto runs = lines(readFile(d / "out" / "barrel_runs.csv"));
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs[0],
            "controller.c_init,run,seed,first_sustained_rolling_s,sustained_reversals_per_10min,phi_residual_median,"
            "phi_range,reversal_interval_cv");
  const BarrelAnalysis a = analyseBarrelRun((d / "out" / "controller.c_init=0.5" / "run-001").string());
  std::istringstream row(runs[4]);
  std::vector<std::string> cells;
  for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
  ASSERT_GE(cells.size(), 7u);
  EXPECT_EQ(cells[0], "0.5");
  EXPECT_EQ(cells[2], "1");
  const double last_row = a.timing.rowInterval() * static_cast<double>(a.roll_smooth.size() - 1);
  EXPECT_DOUBLE_EQ(std::stod(cells[3]), a.first_sustained_rolling_s >= 0 ? a.first_sustained_rolling_s : last_row)
      << "never rolling counts as rolling at the end (censored)";
  EXPECT_EQ(std::stod(cells[5]), a.residual_median);
  EXPECT_EQ(std::stod(cells[6]), a.phi_range);
  const auto stats = store::readCellsTable(o.out_dir, o.grid, "barrel_cells.csv");
  ASSERT_EQ(stats.size(), 2 * store::barrelMetrics().size());
  EXPECT_EQ(stats[0].metric, "first_sustained_rolling_s");
  EXPECT_EQ(stats[0].values.at("controller.c_init"), "1");
}

// An incomplete sweep is refused as gso merge refuses it, naming the missing runs, and no table is written.
TEST(Sweep, TheBarrelTablesRefuseAnIncompleteSweep) {
  const fs::path d = testing_support::freshDir("gso_barrel_study_", "incomplete");
  const campaign::SweepOptions o = barrelSweep(d, "5s");
  fs::remove(d / "out" / "controller.c_init=0.5" / "run-001" / "meta.json");
  try {
    writeBarrelStudyTables(o.out_dir);
    FAIL() << "an incomplete sweep was analysed";
  } catch (const campaign::IncompleteError& e) {
    EXPECT_NE(std::string(e.what()).find("1 of 4 runs are not done"), std::string::npos) << e.what();
    ASSERT_EQ(e.missing().size(), 1u);
    EXPECT_NE(e.missing()[0].dir.find("controller.c_init=0.5/run-001"), std::string::npos) << e.missing()[0].dir;
  }
  EXPECT_FALSE(fs::exists(d / "out" / "barrel_runs.csv"));
  EXPECT_FALSE(fs::exists(d / "out" / "barrel_cells.csv"));
}

}  // namespace
}  // namespace gso::paper
