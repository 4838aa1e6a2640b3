// A run's summary of the contact and of when the robot first rolls (run.cpp), as the Sphere study reads them.
#include "run/run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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

namespace gso {
namespace {

// A run killed after a checkpoint and continued from it writes the trace and the summary of the
// run never stopped, to the byte, and the checkpoints change nothing of the run. The kill is a copy of the run's
// directory while it runs past its second checkpoint (the trace.csv.tmp written further than the checkpoint
// recorded, as a killed run leaves it); for both robots, with the homeokinetic controller and sensor noise.
TEST(RunCheckpoint, ARunContinuedFromItsCheckpointIsTheRunNeverStopped) {
  for (const std::string robot : {"sphere", "barrel"}) {
    const fs::path d = freshDir("checkpoint_", robot);
    const std::string text = "robot: {type: " + robot +
                             ", initial: {orientation: random}}\ncontroller: {type: homeokinetic}\n"
                             "noise: {strength: 0.05}\nduration: 90s\noutput: {checkpoint_every: 20s}\n";
    const auto scene = run::openScene(writeScene(d, text), {});
    run::RunOptions ro;
    ro.out_dir = (d / "whole").string();
    {
      run::Session session(*scene, ro, run::Driver::Scene);
      bool copied = false;
      while (!session.done()) {
        session.step(nullptr);
        if (!copied && session.time() > 47.0) {  // past the checkpoint at 40 s
          fs::copy(d / "whole", d / "killed", fs::copy_options::recursive);
          copied = true;
        }
      }
      ASSERT_TRUE(session.finish().ok);
    }
    EXPECT_FALSE(fs::exists(d / "whole" / run::kCheckpointFile)) << "a whole run keeps no checkpoint";
    ASSERT_TRUE(fs::exists(d / "killed" / run::kCheckpointFile));
    ASSERT_TRUE(fs::exists(d / "killed" / "trace.csv.tmp"));

    ro.out_dir = (d / "killed").string();
    ro.resume = true;
    std::ofstream(d / "killed" / (std::string(run::kCheckpointFile) + ".4242.0.tmp"))
        << "a checkpoint write cut by a kill";
    const run::RunResult continued = run::runScene(*scene, ro);
    EXPECT_FALSE(fs::exists(d / "killed" / (std::string(run::kCheckpointFile) + ".4242.0.tmp")))
        << "a killed checkpoint write's temporary goes";
    ASSERT_TRUE(continued.ok) << continued.error;
    EXPECT_TRUE(readFile(d / "whole" / "trace.csv") == readFile(d / "killed" / "trace.csv")) << robot;
    nlohmann::json whole = nlohmann::json::parse(readFile(d / "whole" / "meta.json"))["summary"];
    nlohmann::json killed = nlohmann::json::parse(readFile(d / "killed" / "meta.json"))["summary"];
    whole.erase("real_time_factor");
    killed.erase("real_time_factor");
    EXPECT_EQ(whole, killed) << robot;

    const auto plain = run::openScene(writeScene(d, text), {"output.checkpoint_every=0"});
    ro.out_dir = (d / "plain").string();
    ro.resume = false;
    ASSERT_TRUE(run::runScene(*plain, ro).ok);
    EXPECT_TRUE(readFile(d / "whole" / "trace.csv") == readFile(d / "plain" / "trace.csv"))
        << robot << ": checkpoints changed the run";
  }
}

// A checkpoint continues only its own run: of other parameters, or none at all, it is refused by name and the
// directory is left as it was; a trace that is not the one it recorded is refused too.
TEST(RunCheckpoint, OnlyItsOwnRunContinuesFromACheckpoint) {
  const fs::path d = freshDir("checkpoint_", "refused");
  const std::string text =
      "controller: {type: homeokinetic}\nduration: 30s\noutput: {checkpoint_every: 10s}\nphysics: {dt: 0.01}\n";
  const auto scene = run::openScene(writeScene(d, text), {});
  run::RunOptions ro;
  ro.out_dir = (d / "run").string();
  {
    run::Session session(*scene, ro, run::Driver::Scene);
    while (session.time() < 15.0) session.step(nullptr);
    fs::copy(d / "run", d / "killed", fs::copy_options::recursive);
  }
  const std::string checkpoint = readFile(d / "killed" / run::kCheckpointFile);
  const std::string trace = readFile(d / "killed" / "trace.csv.tmp");
  ro.out_dir = (d / "killed").string();
  ro.resume = true;
  const auto other = run::openScene(writeScene(d, text), {"seed=5"});
  const std::string message = testing_support::errorOf<UserError>([&] { run::runScene(*other, ro); });
  EXPECT_NE(message.find("it is of another run (other parameters, or another gso): it cannot be continued"),
            std::string::npos)
      << message;
  EXPECT_EQ(readFile(d / "killed" / run::kCheckpointFile), checkpoint);
  EXPECT_TRUE(readFile(d / "killed" / "trace.csv.tmp") == trace);
  std::string flipped = checkpoint;
  flipped[flipped.size() / 2] ^= 0x10;  // a byte in the middle (a double's bit: every tag and length would read)
  std::ofstream(d / "killed" / run::kCheckpointFile, std::ios::binary) << flipped;
  const std::string damaged = testing_support::errorOf<UserError>([&] { run::runScene(*scene, ro); });
  EXPECT_NE(damaged.find("damaged: its content has another hash than it records"), std::string::npos) << damaged;
  EXPECT_TRUE(readFile(d / "killed" / "trace.csv.tmp") == trace);
  std::ofstream(d / "killed" / run::kCheckpointFile, std::ios::binary) << checkpoint;
  std::ofstream(d / "killed" / "trace.csv.tmp", std::ios::binary) << "t,x0\n";
  const std::string cut = testing_support::errorOf<UserError>([&] { run::runScene(*scene, ro); });
  EXPECT_NE(cut.find("are not the ones its checkpoint recorded"), std::string::npos) << cut;
  ro.out_dir = (d / "none").string();
  const std::string none = testing_support::errorOf<UserError>([&] { run::runScene(*scene, ro); });
  EXPECT_NE(none.find("there is none to continue from"), std::string::npos) << none;
}

}  // namespace
}  // namespace gso
