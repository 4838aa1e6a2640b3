#include "paper/sphere_study.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "support/test_files.h"

#include "campaign/batch.h"
#include "core/error.h"
#include "store/stats.h"

namespace gso::paper {
namespace {

namespace fs = std::filesystem;
using gso::testing_support::readFile;
using gso::testing_support::writeScene;
using ::testing::HasSubstr;
const auto userErrorOf = testing_support::errorOf<UserError>;

// A cell of a study, made by the batch runner: the unguided group drives the masses gently, the "guided" ones
// harder, so that the groups differ as a reward would make them.
void runGroup(const std::string& scene, const fs::path& out, double amplitude, const std::string& extra = "") {
  campaign::BatchOptions b;
  b.scene_file = scene;
  b.overrides = {"controller.amplitude=[" + std::to_string(amplitude) + "," + std::to_string(amplitude) + "," +
                 std::to_string(amplitude) + "]"};
  if (!extra.empty()) b.overrides.push_back(extra);
  b.runs = 3;
  b.jobs = 2;
  b.out_dir = out.string();
  campaign::runBatch(b);
}

std::vector<std::vector<std::string>> table(const fs::path& file) { return testing_support::readCsvCells(file); }

std::vector<double> runMeans(const fs::path& batch, const char* measure) {
  std::vector<double> v;
  for (int i = 0; i < 3; ++i) {
    std::ifstream in(batch / ("run-00" + std::to_string(i)) / "meta.json");
    v.push_back(nlohmann::json::parse(in)["summary"][measure].get<double>());
  }
  return v;
}

TEST(SphereStudy, TablesCompareEachGuidedGroupWithItsCellsUnguidedRunsOnTheRewardedMeasure) {
  const fs::path d = gso::testing_support::freshDir("gso_sphere_study_", "tables");
  const std::string scene = writeScene(d,
                                       "robot: {type: sphere, initial: {orientation: random}}\n"
                                       "controller: {type: sine}\n"
                                       "duration: 4s\n");
  const fs::path cell = d / "study" / "foam_spin0_pid_2007_04";
  runGroup(scene, cell / "unguided", 0.3);
  runGroup(scene, cell / "speed_paper", 0.9, "reward.scale=1.5");
  runGroup(scene, cell / "spin_code", 0.9);
  EXPECT_EQ(writeSphereStudyTables((d / "study").string()), 9);

  const auto runs = table(d / "study" / "sphere_runs.csv");
  ASSERT_EQ(runs.size(), 10u);
  EXPECT_EQ(runs[0][0], "cell");
  EXPECT_EQ(runs[1][0], "foam_spin0_pid_2007_04");
  EXPECT_EQ(runs[1][1], "speed_paper") << "groups in name order";

  const auto cells = table(d / "study" / "sphere_cells.csv");
  ASSERT_EQ(cells.size(), 4u);
  const std::vector<std::string>& header = cells[0];
  auto at = [&](const std::vector<std::string>& row, const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return row.at(static_cast<size_t>(it - header.begin()));
  };
  ASSERT_EQ(cells[1][1], "speed_paper");
  ASSERT_EQ(cells[2][1], "spin_code");
  ASSERT_EQ(cells[3][1], "unguided");
  EXPECT_EQ(at(cells[1], "n"), "3");
  EXPECT_EQ(std::stod(at(cells[1], "duration_s")), 4.0);
  EXPECT_EQ(std::stod(at(cells[1], "reward_scale")), 1.5) << "the scale the group ran with, from its batch.json";

  const store::Comparison speed =
      store::compare(runMeans(cell / "speed_paper", "mean_speed"), runMeans(cell / "unguided", "mean_speed"));
  EXPECT_DOUBLE_EQ(std::stod(at(cells[1], "ratio")), speed.ratio);
  EXPECT_DOUBLE_EQ(std::stod(at(cells[1], "p")), speed.p);
  EXPECT_DOUBLE_EQ(std::stod(at(cells[1], "hedges_g")), speed.hedges_g);
  EXPECT_GT(speed.ratio, 1.0) << "the harder drive rolls faster";
  const store::Comparison spin =
      store::compare(runMeans(cell / "spin_code", "mean_abs_omega_z"), runMeans(cell / "unguided", "mean_abs_omega_z"));
  EXPECT_DOUBLE_EQ(std::stod(at(cells[2], "ratio")), spin.ratio) << "a spin group is compared by |w_z|";
  EXPECT_EQ(at(cells[3], "ratio"), "") << "the unguided group is the reference";
  EXPECT_EQ(at(cells[3], "never_rolling"), "3") << "4-s runs never have a whole minute above 0.5 m/s";
  EXPECT_EQ(std::stod(at(cells[3], "first_rolling_median_s")), 4.0) << "a run that never rolls counts at its end";

  const std::string first = readFile(d / "study" / "sphere_cells.csv");
  writeSphereStudyTables((d / "study").string());
  EXPECT_EQ(readFile(d / "study" / "sphere_cells.csv"), first) << "the tables are a function of the runs";
}

TEST(SphereStudy, RefusesACellWithoutUnguidedRunsAndARunThatIsNotComplete) {
  const fs::path d = gso::testing_support::freshDir("gso_sphere_study_", "refusals");
  const std::string scene = writeScene(d, "robot: {type: sphere}\ncontroller: {type: sine}\nduration: 1s\n");
  runGroup(scene, d / "study" / "none_spin0_pid_2007_04" / "speed_paper", 0.5);
  EXPECT_THAT(userErrorOf([&] { writeSphereStudyTables((d / "study").string()); }),
              HasSubstr("none_spin0_pid_2007_04': the cell has no 'unguided' group"));
  runGroup(scene, d / "study" / "none_spin0_pid_2007_04" / "unguided", 0.5);
  const fs::path meta = d / "study" / "none_spin0_pid_2007_04" / "unguided" / "run-001" / "meta.json";
  std::ifstream in(meta);
  nlohmann::json j = nlohmann::json::parse(in);
  in.close();
  j["status"] = "running";
  std::ofstream(meta) << j.dump();
  EXPECT_THAT(userErrorOf([&] { writeSphereStudyTables((d / "study").string()); }),
              HasSubstr("unguided/run-001': the run is not complete (its meta.json is damaged: status \"running\", "
                        "not \"complete\")"));
  EXPECT_FALSE(fs::exists(d / "study" / "sphere_cells.csv")) << "nothing half-written";
  EXPECT_THAT(userErrorOf([&] { writeSphereStudyTables((d / "nothing").string()); }), HasSubstr("not a directory"));
}

}  // namespace
}  // namespace gso::paper
