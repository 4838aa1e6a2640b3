// A run's summary of the contact and of when the robot first rolls (run.cpp), as the Sphere study reads them.
#include "run/run.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "run/scenes.h"
#include "support/test_files.h"

namespace gso {
namespace {

namespace fs = std::filesystem;
using testing_support::freshDir;
using testing_support::readFile;
using testing_support::writeScene;

nlohmann::json runSummary(const std::string& name, const std::string& scene_text) {
  const fs::path d = freshDir("run", name);
  const auto scene = run::openScene(writeScene(d, scene_text), {});
  run::RunOptions ro;
  ro.out_dir = (d / "run").string();
  const run::RunResult r = run::runScene(*scene, ro);
  EXPECT_TRUE(r.ok) << r.error;
  return nlohmann::json::parse(readFile(d / "run" / "meta.json"))["summary"];
}

const char* const kSine =
    "controller: {type: sine, amplitude: [0.8, 0.8, 0.8], frequency: [0.25, 0.15, 0.2], phase: [0, 1, 2]}\n"
    "duration: 150s\n";

// On the firm no-slip ground the driven Sphere never leaves it and its contact point does not slide; it rolls
// from the first minute on (measured: mean |v| 0.84 m/s over the first minute of the sine drive).
TEST(RunSummary, TheFirmGroundHoldsTheContactAndTheSineDriveRollsAtOnce) {
  const nlohmann::json s = runSummary("firm", kSine);
  EXPECT_EQ(s["airborne_fraction"], 0.0);
  EXPECT_EQ(s["slip_fraction"], 0.0);
  EXPECT_LT(s["mean_slip_power"].get<double>(), 1e-6);
  EXPECT_EQ(s["first_rolling_s"], 0.0);
}

// On the April-2007 foam contact the same drive slides most of the time and loses about half a watt to the
// slip (bench/ode-check: 0.85 of the steps faster than 0.1 m/s, 0.46 W over 600 s, in ODE 0.88 and 0.50 W).
TEST(RunSummary, TheFoamContactSlides) {
  const nlohmann::json s = runSummary("foam", std::string(kSine) + "physics: {contact: {preset: ode_foam_2007_04}}\n");
  EXPECT_EQ(s["airborne_fraction"], 0.0);
  EXPECT_GT(s["slip_fraction"].get<double>(), 0.5);
  EXPECT_GT(s["mean_slip_power"].get<double>(), 0.1);
}

// A Sphere that never moves never rolls: first_rolling_s is null; a minute only counts when whole.
TEST(RunSummary, ARobotAtRestNeverRolls) {
  const nlohmann::json s = runSummary("rest", "controller: {type: constant, motors: [0, 0, 0]}\nduration: 90s\n");
  EXPECT_TRUE(s["first_rolling_s"].is_null());
  EXPECT_EQ(s["airborne_fraction"], 0.0);
}

// A campaign reads its scene file once: a scene opened from the source later is the file as it was read, however
// the file has changed since (a sweep's cells and a batch's runs all see one version of the scene).
TEST(SceneSource, OpensTheSceneAsTheFileWasWhenRead) {
  const fs::path d = freshDir("run", "scene_source");
  const std::string file = writeScene(d, "seed: 3\nduration: 2s\n");
  const run::SceneSource source(file, {"duration=4s"});
  writeScene(d, "seed: 9\nduration: 7s\nrobot: {type: barrel}\n");
  const auto scene = source.open({"seed=5"});
  EXPECT_EQ(scene->params.seed, 5) << "the overrides come after the file's values";
  EXPECT_EQ(scene->params.duration, 4.0);
  EXPECT_EQ(scene->params.robot.type, "sphere") << "the file's edit is not seen";
  EXPECT_EQ(scene->file, file);
  EXPECT_EQ(source.with({"duration=6s"}).open()->params.duration, 6.0);
  EXPECT_EQ(source.open()->params.seed, 3);
  fs::remove(file);
  EXPECT_EQ(source.open()->params.seed, 3) << "nor its removal";
  EXPECT_THROW(run::SceneSource(file, {}), UserError) << "a missing file is refused when the source is made";
}

}  // namespace
}  // namespace gso
