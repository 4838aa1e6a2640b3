#include "run/record.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "physics/robot.h"
#include "run/run.h"
#include "run/scenes.h"
#include "support/test_files.h"

namespace gso::run {
namespace {

namespace fs = std::filesystem;

TEST(RecordSchema, TheTraceHeaderIsTheSchema) {
  const fs::path d = testing_support::freshDir("record", "header");
  for (const char* robot : {"sphere", "barrel"}) {
    const auto scene =
        openScene("", {std::string("robot.type=") + robot, "controller.type=homeokinetic", "duration=0.1",
                       robot == std::string("barrel") ? "controller.model_s=none" : "seed=0"});
    RunOptions ro;
    ro.out_dir = (d / robot).string();
    ASSERT_TRUE(runScene(*scene, ro).ok);
    const std::string trace = testing_support::readFile(d / robot / "trace.csv");
    const RecordSchema schema = traceSchema(*scene);
    std::string header;
    for (const auto& n : schema.names()) header += (header.empty() ? "" : ",") + n;
    EXPECT_EQ(trace.substr(0, trace.find('\n')), header) << robot;
    // Every row has as many cells as the schema has columns.
    const std::string row =
        trace.substr(trace.find('\n') + 1, trace.find('\n', trace.find('\n') + 1) - trace.find('\n') - 1);
    EXPECT_EQ(static_cast<size_t>(std::count(row.begin(), row.end(), ',')) + 1, schema.size()) << robot;
  }
}

TEST(RecordSchema, FlattenFollowsTheGroups) {
  const RecordSchema s = RecordSchema::run(2, 2, 2, {ColumnGroup::scalar("k", "", "a controller internal")});
  ASSERT_EQ(s.size(), 1u + 2 + 2 + 2 + 1 + 1 + 3 + 4 + 3 + 3 + 1 + 2 + 1);
  physics::Observation o;
  o.time = 9;
  o.position = {1, 2, 3};
  o.quaternion = {1, 0, 0, 0};
  o.velocity = {3, 4, 0};
  o.omega = {0, 0, 7};
  o.sliders = {0.1, 0.2, 0.3};
  o.kinetic_energy = 5;
  o.potential_energy = 6;
  const double x[2] = {0.5, 0.6}, xn[2] = {0.55, 0.65}, y[2] = {-1, 1}, k[1] = {42};
  std::vector<double> row(s.size());
  s.flatten(StepRecord{o.time, x, xn, y, 0.25, k, &o}, row.data());
  const std::vector<std::string> names = s.names();
  auto at = [&](const std::string& name) {
    return row[static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin())];
  };
  EXPECT_EQ(at("t"), 9);
  EXPECT_EQ(at("x1"), 0.6);
  EXPECT_EQ(at("xn0"), 0.55);
  EXPECT_EQ(at("y1"), 1);
  EXPECT_EQ(at("reward"), 0.25);
  EXPECT_EQ(at("k"), 42);
  EXPECT_EQ(at("pos_z"), 3);
  EXPECT_EQ(at("omega_z"), 7);
  EXPECT_EQ(at("speed"), 5);
  EXPECT_EQ(at("slider1"), 0.2);
  EXPECT_EQ(at("energy"), 11);
  EXPECT_EQ(std::find(names.begin(), names.end(), "slider2"), names.end());
}

// The names readers use are the schema's names.
TEST(RecordSchema, ReadersNameColumnsTheSchemaHas) {
  const auto scene = openScene("", {"controller.type=homeokinetic"});
  const std::vector<std::string> names = traceSchema(*scene).names();
  auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  using namespace column;
  for (const char* n : {kTime, kReward, kSpeed, kEnergy, kPhi, kPhiResidual}) EXPECT_TRUE(has(n)) << n;
  for (const char* n : kPosition) EXPECT_TRUE(has(n)) << n;
  for (const char* n : kQuaternion) EXPECT_TRUE(has(n)) << n;
  for (const char* n : kVelocity) EXPECT_TRUE(has(n)) << n;
  for (const char* n : kOmega) EXPECT_TRUE(has(n)) << n;
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(has(sensor(i)) && has(seenSensor(i)) && has(motor(i)) && has(slider(i))) << i;
  }
}

TEST(CsvSink, WritesNothingUnlessCommitted) {
  const fs::path d = testing_support::freshDir("record", "sink");
  const RecordSchema s = RecordSchema::replay(1, 1, {});
  const double row[4] = {0.5, 0.1, -0.2, 0.0};
  {
    CsvSink sink((d / "a.csv").string(), s);
    sink.write(row);
  }
  EXPECT_TRUE(fs::is_empty(d));
  {
    CsvSink sink((d / "b.csv").string(), s);
    sink.write(row);
    sink.commit();
  }
  EXPECT_EQ(testing_support::readFile(d / "b.csv"), "t,xn0,y0,reward\n0.5,0.1,-0.2,0\n");
}

TEST(CsvSink, BackgroundFormattingWritesTheSameFile) {
  const fs::path d = testing_support::freshDir("record", "background");
  const RecordSchema s = RecordSchema::replay(1, 1, {});
  // Rows that are not a multiple of the thread's chunk, with values of every magnitude and sign.
  std::vector<double> rows;
  for (int r = 0; r < 3001; ++r) {
    rows.insert(rows.end(),
                {r * 0.02, std::sin(r) * std::pow(10.0, r % 37 - 18), -1.0 / (r + 1), r % 7 == 0 ? 0.0 : 1e300});
  }
  for (const auto& [name, formatting] :
       {std::pair{"inline.csv", Formatting::Inline}, {"background.csv", Formatting::Background}}) {
    CsvSink sink((d / name).string(), s, formatting);
    for (size_t r = 0; r < rows.size() / 4; ++r) sink.write(&rows[4 * r]);
    sink.commit();
  }
  const std::string inline_file = testing_support::readFile(d / "inline.csv");
  EXPECT_EQ(std::count(inline_file.begin(), inline_file.end(), '\n'), 3002);
  EXPECT_EQ(testing_support::readFile(d / "background.csv"), inline_file);
  {
    CsvSink sink((d / "abandoned.csv").string(), s, Formatting::Background);
    for (size_t r = 0; r < rows.size() / 4; ++r) sink.write(&rows[4 * r]);
  }
  EXPECT_FALSE(fs::exists(d / "abandoned.csv"));
  EXPECT_FALSE(fs::exists(d / "abandoned.csv.tmp"));
}

}  // namespace
}  // namespace gso::run
