#include "campaign/sweep.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "support/test_files.h"

#include "core/error.h"

namespace gso::campaign {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* kShortScene =
    "robot: {type: sphere, initial: {orientation: random}}\n"
    "controller: {type: sine}\n"
    "duration: 2s\n";

using gso::testing_support::readFile;
using gso::testing_support::writeScene;
const auto userErrorOf = testing_support::errorOf<UserError>;

fs::path tempDir(const std::string& name) { return gso::testing_support::freshDir("gso_sweep_", name); }

SweepOptions options(const std::string& scene, const fs::path& out) {
  SweepOptions o;
  o.scene_file = scene;
  o.grid = {parseGridAxis("physics.contact.rolling_friction=0.05,0.1"),
            parseGridAxis("physics.contact.friction=0.8,1.6")};
  o.runs = 2;
  o.seed0 = 3;
  o.jobs = 2;
  o.out_dir = out.string();
  return o;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) v.push_back(l);
  return v;
}

TEST(Sweep, CellsAreTheGridsProductNamedFromTheirValues) {
  const auto cells = sweepCells({parseGridAxis("a.b=1,2"), parseGridAxis("c=x,y,z")});
  ASSERT_EQ(cells.size(), 6u);
  EXPECT_EQ(cells[0].dir, "a.b=1,c=x");
  EXPECT_EQ(cells[1].dir, "a.b=1,c=y");
  EXPECT_EQ(cells[5].dir, "a.b=2,c=z");
  EXPECT_EQ(cells[5].values.at("a.b"), "2");
  EXPECT_EQ(cells[5].values.at("c"), "z");
  EXPECT_EQ(parseGridAxis("reward.scale=1.5,3").values, (std::vector<std::string>{"1.5", "3"}));
}

TEST(Sweep, BadGridsAreRefusedBeforeAnythingIsWritten) {
  EXPECT_THAT(userErrorOf([] { parseGridAxis("reward.scale"); }), HasSubstr("--grid 'reward.scale': expected key="));
  EXPECT_THAT(userErrorOf([] { parseGridAxis("=1,2"); }), HasSubstr("expected key=value1,value2"));
  EXPECT_THAT(userErrorOf([] { parseGridAxis("k="); }), HasSubstr("no values"));
  EXPECT_THAT(userErrorOf([] {
                sweepCells({parseGridAxis("k=1,"), parseGridAxis("j=1")});
              }),
              HasSubstr("--grid k: value '' is not a plain number or word"));
  EXPECT_THAT(userErrorOf([] { sweepCells({parseGridAxis("k=a/b")}); }), HasSubstr("value 'a/b' is not a plain"));
  EXPECT_THAT(userErrorOf([] { sweepCells({parseGridAxis("k=..")}); }), HasSubstr("value '..' is not a plain"));
  EXPECT_THAT(userErrorOf([] { sweepCells({parseGridAxis("k=1,1")}); }), HasSubstr("value '1' is given twice"));
  EXPECT_THAT(userErrorOf([] {
                sweepCells({parseGridAxis("k=1"), parseGridAxis("k=2")});
              }),
              HasSubstr("key 'k' is given twice"));
  EXPECT_THAT(userErrorOf([] { sweepCells({parseGridAxis("seed=1,2")}); }), HasSubstr("'seed' is not a grid key"));
  EXPECT_THAT(userErrorOf([] { sweepCells({}); }), HasSubstr("at least one --grid"));

  const fs::path d = tempDir("bad");
  const std::string scene = writeScene(d, kShortScene);
  SweepOptions o = options(scene, d / "out");
  o.grid = {parseGridAxis("reward.no_such_key=1,2")};
  EXPECT_THAT(userErrorOf([&] { runSweep(o); }), HasSubstr("reward.no_such_key"));
  o.grid = {parseGridAxis("reward.scale=1.5,-2")};
  const std::string range = userErrorOf([&] { runSweep(o); });
  EXPECT_THAT(range, HasSubstr("--grid"));
  EXPECT_THAT(range, HasSubstr("reward.scale"));
  EXPECT_THAT(range, HasSubstr("-2"));
  o.grid = {parseGridAxis("reward.scale=1.5,3")};
  o.runs = 0;
  EXPECT_THAT(userErrorOf([&] { runSweep(o); }), HasSubstr("--runs must be at least 1"));
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Sweep, TablesHoldEveryRunAndCellTidily) {
  const fs::path d = tempDir("tables");
  const std::string scene = writeScene(d, kShortScene);
  const SweepOptions o = options(scene, d / "out");
  const SweepResult r = runSweep(o);
  EXPECT_TRUE(r.summarised);
  EXPECT_EQ(r.cells, 4);
  EXPECT_EQ(r.complete, 8);

  const auto runs = lines(readFile(d / "out" / "runs.csv"));
  ASSERT_EQ(runs.size(), 9u);
  EXPECT_EQ(
      runs[0],
      "physics.contact.rolling_friction,physics.contact.friction,run,seed,status,mean_speed,std_speed,mean_abs_omega_z,"
      "distance");
  EXPECT_THAT(runs[1], ::testing::StartsWith("0.05,0.8,0,3,complete,"));
  EXPECT_THAT(runs[8], ::testing::StartsWith("0.1,1.6,1,4,complete,"));
  // Each row is its run's own summary row, with the grid values in front.
  const auto cell_rows =
      lines(readFile(d / "out" / "physics.contact.rolling_friction=0.1,physics.contact.friction=1.6" / "summary.csv"));
  EXPECT_EQ(runs[8], "0.1,1.6," + cell_rows[2]);

  const auto cells = store::readCellsTable(d / "out", o.grid, "cells.csv");
  ASSERT_EQ(cells.size(), 12u);  // 4 cells x 3 metrics
  const nlohmann::json summary = nlohmann::json::parse(
      readFile(d / "out" / "physics.contact.rolling_friction=0.05,physics.contact.friction=1.6" / "summary.json"));
  const store::CellStatistic& c = cells[3];  // the second cell's first metric
  EXPECT_EQ(c.values.at("physics.contact.rolling_friction"), "0.05");
  EXPECT_EQ(c.values.at("physics.contact.friction"), "1.6");
  EXPECT_EQ(c.metric, "mean_speed");
  EXPECT_EQ(c.n, 2);
  EXPECT_EQ(c.mean, summary["statistics"]["mean_speed"]["mean"].get<double>());
  EXPECT_EQ(c.std, summary["statistics"]["mean_speed"]["std"].get<double>());
  // The grid matters: the rolling friction changes the runs.
  EXPECT_NE(cells[0].mean, cells[6].mean);

  const nlohmann::json record = nlohmann::json::parse(readFile(d / "out" / "sweep.json"));
  EXPECT_EQ(record["grid"][0]["key"], "physics.contact.rolling_friction");
  EXPECT_EQ(record["cells"].size(), 4u);
  EXPECT_EQ(record["scene_file"], fs::absolute(scene).lexically_normal().string());
}

TEST(Sweep, ShardsAndAMergeGiveTheWholeSweepsBytes) {
  const fs::path d = tempDir("shards");
  const std::string scene = writeScene(d, kShortScene);
  runSweep(options(scene, d / "whole"));
  const int k = 3;
  std::vector<std::thread> shards;
  for (int i = 1; i <= k; ++i) {
    shards.emplace_back([&, i] {
      SweepOptions o = options(scene, d / "sharded");
      o.jobs = 1;
      o.shard = {i, k};
      const SweepResult r = runSweep(o);
      EXPECT_FALSE(r.summarised);
    });
  }
  for (auto& t : shards) t.join();
  EXPECT_FALSE(fs::exists(d / "sharded" / "runs.csv"));
  EXPECT_TRUE(mergeSweep((d / "sharded").string()).summarised);
  for (const char* f : {"sweep.json", "runs.csv", "cells.csv"}) {
    EXPECT_EQ(readFile(d / "whole" / f), readFile(d / "sharded" / f)) << f;
  }
  for (const SweepCell& c : sweepCells(options(scene, d).grid)) {
    for (const char* f : {"batch.json", "summary.csv", "summary.json", "run-000/trace.csv", "run-001/trace.csv"}) {
      EXPECT_TRUE(readFile(d / "whole" / c.dir / f) == readFile(d / "sharded" / c.dir / f)) << c.dir << "/" << f;
    }
  }
}

TEST(Sweep, AnIncompleteSweepIsNotMergedAndAChangedOneIsRefused) {
  const fs::path d = tempDir("incomplete");
  const std::string scene = writeScene(d, kShortScene);
  SweepOptions o = options(scene, d / "out");
  o.shard = {2, 4};  // items 1 and 5: run 1 of the first and of the third cell
  runSweep(o);
  try {
    mergeSweep((d / "out").string());
    ADD_FAILURE() << "merged an incomplete sweep";
  } catch (const IncompleteError& e) {
    EXPECT_THAT(e.what(), HasSubstr("6 of 8 runs are not done"));
    ASSERT_EQ(e.missing().size(), 6u);
    EXPECT_EQ(e.missing()[0].dir,
              (d / "out" / "physics.contact.rolling_friction=0.05,physics.contact.friction=0.8" / "run-000").string());
    EXPECT_EQ(e.missing()[0].seed, 3);
  }
  EXPECT_FALSE(fs::exists(d / "out" / "cells.csv"));
  const std::string record = readFile(d / "out" / "sweep.json");
  SweepOptions changed = options(scene, d / "out");
  changed.grid[1] = parseGridAxis("physics.contact.friction=0.8,1.2");
  const std::string msg = userErrorOf([&] { runSweep(changed); });
  EXPECT_THAT(msg, HasSubstr("holds a different sweep"));
  EXPECT_THAT(msg, HasSubstr("grid was"));
  EXPECT_EQ(readFile(d / "out" / "sweep.json"), record);
  EXPECT_FALSE(fs::exists(d / "out" / "physics.contact.rolling_friction=0.05,physics.contact.friction=1.2"));
  changed = options(scene, d / "out");
  changed.runs = 3;
  EXPECT_THAT(userErrorOf([&] { runSweep(changed); }), HasSubstr("runs was 2, now 3"));
}

// A cell holding a batch of other parameters (run there by hand, into the cell's directory) is not taken for the
// cell: gso merge refuses it, naming the difference, as gso sweep refuses the directory, instead of labelling its
// runs with the cell's grid value.
TEST(Sweep, AMergeRefusesACellHoldingAnotherBatch) {
  const fs::path d = tempDir("foreign_cell");
  const std::string scene = writeScene(d, kShortScene);
  SweepOptions o = options(scene, d / "out");
  o.grid = {parseGridAxis("physics.contact.friction=0.8,1.6")};
  runSweep(o);
  const fs::path cell = d / "out" / "physics.contact.friction=0.8";
  fs::remove_all(cell);
  BatchOptions foreign;
  foreign.scene_file = scene;
  foreign.overrides = {"physics.contact.friction=1.2"};
  foreign.runs = 2;
  foreign.seed0 = 3;
  foreign.jobs = 1;
  foreign.out_dir = cell.string();
  runBatch(foreign);
  const std::string cells = readFile(d / "out" / "cells.csv");
  const std::string msg = userErrorOf([&] { mergeSweep((d / "out").string()); });
  EXPECT_THAT(msg, HasSubstr("'" + cell.string() +
                             "' holds a batch that is not the sweep's cell "
                             "physics.contact.friction=0.8 (batch.json: overrides was "
                             "[\"physics.contact.friction=1.2\"], now [\"physics.contact.friction=0.8\"])"));
  EXPECT_EQ(readFile(d / "out" / "cells.csv"), cells) << "the tables are not rewritten";
  EXPECT_THAT(userErrorOf([&] { runSweep(o); }), HasSubstr("holds a different batch"));
}

}  // namespace
}  // namespace gso::campaign
