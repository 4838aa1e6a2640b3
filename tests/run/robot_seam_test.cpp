// The robot seam: a robot defined in one place, outside src/, runs, records and renders through the same
// code as the built-in ones. The test robot is a Sphere with two sliders (body x and y) and two sensors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "physics/robot.h"
#include "physics/robot_definition.h"
#include "render/video_api.h"
#include "run/replay.h"
#include "run/run.h"
#include "run/scenes.h"
#include "run/video.h"
#include "support/test_files.h"

namespace gso {
namespace {

namespace fs = std::filesystem;
using testing_support::freshDir;
using testing_support::readFile;
using testing_support::writeScene;

// The whole definition of the test robot: a spherical shell, masses on body x and y only.
physics::RobotDefinition defineTwoSliderSphere(const physics::RobotParams& p) {
  physics::RobotDefinition d = physics::baseDefinition(p);
  d.shape = physics::ShellShape::Sphere;
  const double moment = 0.4 * d.radius * d.radius;  // a solid ball, per unit mass
  d.shell_unit_inertia = {moment, moment, moment};
  d.slider_axes = {0, 1};
  d.sensor_axes = {0, 1};
  d.random_orientation = [](Rng& rng) {
    const double yaw = rng.uniform(-3.14159, 3.14159);
    return physics::Rotation3{std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1};
  };
  d.shell_rgba = {0.70f, 0.90f, 0.70f, 0.25f};
  return d;
}

// A Sphere with three sliders but only two sensors (body x and y): n = 2 sensors, m = 3 motors.
physics::RobotDefinition defineThreeMotorTwoSensorSphere(const physics::RobotParams& p) {
  physics::RobotDefinition d = defineTwoSliderSphere(p);
  d.slider_axes = {0, 1, 2};
  return d;
}

void registerTestRobot() {
  static std::once_flag once;
  std::call_once(once, [] {
    physics::registerRobot("sphere2", defineTwoSliderSphere);
    physics::registerRobot("sphere_2s3m", defineThreeMotorTwoSensorSphere);
  });
}

const char* kScene =
    "robot: {type: sphere2, initial: {orientation: random}}\n"
    "controller: {type: homeokinetic}\n"
    "duration: 4s\n"
    "seed: 3\n";

TEST(RobotSeam, ATestRobotIsListedAndBuilt) {
  registerTestRobot();
  const auto names = physics::robotTypes();
  EXPECT_NE(std::find(names.begin(), names.end(), "sphere2"), names.end());
  physics::RobotParams p;
  p.type = "sphere2";
  Rng rng(1);
  physics::PhysicsParams physics;
  physics::Robot robot(p, physics, rng);
  EXPECT_EQ(robot.numSensors(), 2);
  EXPECT_EQ(robot.numMotors(), 2);
  double x[2];
  robot.sensors(x);
  EXPECT_NEAR(x[0], 0.0, 1e-12);  // body x and y horizontal at rest
  EXPECT_NEAR(x[1], 0.0, 1e-12);
  EXPECT_THROW(physics::registerRobot("sphere2", defineTwoSliderSphere), std::logic_error);
}

// A definition the step cannot take (two sliders on one axis, a shell whose moments no body has, a cylinder without
// length) is refused where it is built, not stepped wrongly (the step's topology assumptions checked).
TEST(RobotSeam, ADefinitionTheStepCannotTakeIsRefusedWhereItIsBuilt) {
  static std::once_flag once;
  std::call_once(once, [] {
    physics::registerRobot("test_twin_sliders", [](const physics::RobotParams& p) {
      physics::RobotDefinition d = defineTwoSliderSphere(p);
      d.slider_axes = {0, 0};
      return d;
    });
    physics::registerRobot("test_bad_inertia", [](const physics::RobotParams& p) {
      physics::RobotDefinition d = defineTwoSliderSphere(p);
      d.shell_unit_inertia = {1.0, 0.1, 0.1};
      return d;
    });
    physics::registerRobot("test_flat_cylinder", [](const physics::RobotParams& p) {
      physics::RobotDefinition d = defineTwoSliderSphere(p);
      d.shape = physics::ShellShape::Cylinder;
      return d;
    });
  });
  for (const auto& [type, message] : std::vector<std::pair<std::string, std::string>>{
           {"test_twin_sliders", "two sliders on body axis 0 (the step assumes orthogonal sliders)"},
           {"test_bad_inertia", "the shell's principal moments are not those of a body"},
           {"test_flat_cylinder", "a cylinder without length"}}) {
    physics::RobotParams p;
    p.type = type;
    try {
      physics::defineRobot(p);
      ADD_FAILURE() << type;
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(RobotSeam, ATestRobotRunsRecordsAndRenders) {
  registerTestRobot();
  const fs::path d = freshDir("seam", "run");
  const auto scene = run::openScene(writeScene(d, kScene), {});
  run::RunOptions ro;
  ro.out_dir = (d / "run").string();
  const run::RunResult r = run::runScene(*scene, ro);
  ASSERT_TRUE(r.ok) << r.error;

  // Recorded: two sensors, two motors, two sliders, and the robot's type in the metadata.
  std::ifstream trace(d / "run" / "trace.csv");
  std::string header;
  std::getline(trace, header);
  for (const char* column : {",x0,", ",x1,", ",xn1,", ",y1,", ",slider1,"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column << " in " << header;
  }
  for (const char* column : {",x2,", ",y2,", ",slider2,"}) {
    EXPECT_EQ(header.find(column), std::string::npos) << column << " in " << header;
  }
  const nlohmann::json meta = nlohmann::json::parse(readFile(d / "run" / "meta.json"));
  EXPECT_EQ(meta["params"]["robot"]["type"], "sphere2");
  EXPECT_EQ(meta["summary"]["control_steps"], 200);

  // Rendered from the recording, with the robot's own description, through the whole video pipeline.
  run::VideoOptions vo;
  vo.out_file = (d / "seam.mp4").string();
  vo.overrides = {"video.renderer=blank", "video.width=64", "video.height=48", "video.fps=10", "video.codec=mp4v"};
  const run::VideoResult v = run::renderRunVideo((d / "run").string(), vo, render::builtinVideoApi);
  EXPECT_EQ(v.frames, 40);  // 0 .. 3.98 s at 10 fps: the last row is at t = 3.98 s
  EXPECT_EQ(v.renderer, "null renderer");
  EXPECT_GT(fs::file_size(vo.out_file), 0u);
#ifdef GSO_HAVE_OSMESA
  vo.out_file = (d / "seam-gl.mp4").string();
  vo.overrides = {"video.width=64", "video.height=48", "video.fps=2", "video.codec=mp4v", "video.msaa=0"};
  const run::VideoResult gl = run::renderRunVideo((d / "run").string(), vo, render::builtinVideoApi);
  EXPECT_EQ(gl.frames, 8);
  EXPECT_NE(gl.renderer.find("llvmpipe"), std::string::npos) << gl.renderer;
#endif
}

// gso replay takes the motor count from the robot, not from the sensor count: with 2 sensors and 3 motors
// it reproduces all three motor columns of the run that recorded the sensors.
TEST(RobotSeam, AReplayOfARobotWithMoreMotorsThanSensorsReproducesEveryMotor) {
  registerTestRobot();
  const fs::path d = freshDir("seam", "replay_2s3m");
  const std::string file = writeScene(d,
                                      "robot: {type: sphere_2s3m, initial: {orientation: random}}\n"
                                      "controller: {type: homeokinetic, pinv_regularisation: 0.001}\n"
                                      "duration: 3s\n"
                                      "seed: 5\n");
  const auto scene = run::openScene(file, {});
  run::RunOptions ro;
  ro.out_dir = (d / "run").string();
  ASSERT_TRUE(run::runScene(*scene, ro).ok);
  const run::ReplayResult r = run::replaySensors(*scene, (d / "run" / "trace.csv").string(), (d / "replay").string());
  EXPECT_EQ(r.sensors, 2);
  const auto run = testing_support::readCsvCells(d / "run" / "trace.csv");
  const auto rep = testing_support::readCsvCells(d / "replay" / "trace.csv");
  ASSERT_EQ(run.size(), rep.size());
  for (const char* y : {"y0", "y1", "y2"}) {
    const auto rc = std::find(run[0].begin(), run[0].end(), y);
    const auto pc = std::find(rep[0].begin(), rep[0].end(), y);
    ASSERT_NE(rc, run[0].end()) << y;
    ASSERT_NE(pc, rep[0].end()) << y << " is not in the replay's trace";
    for (size_t k = 1; k < run.size(); ++k) {
      ASSERT_EQ(rep[k][pc - rep[0].begin()], run[k][rc - run[0].begin()]) << y << " row " << k;
    }
  }
  EXPECT_EQ(std::find(rep[0].begin(), rep[0].end(), "y3"), rep[0].end());
}

TEST(RobotSeam, TheDescriptionHasARailAndAMassPerSlider) {
  registerTestRobot();
  physics::RobotParams p;
  p.type = "sphere2";
  const physics::RobotDefinition robot = physics::defineRobot(p);
  const double sliders[2] = {0.1, -0.05};
  const SceneDescription s = physics::describe(robot, Pose{}, sliders, 1.5);
  ASSERT_EQ(s.primitives.size(), 5u);
  EXPECT_EQ(s.primitives[0].role, "axis");
  EXPECT_EQ(s.primitives[1].role, "mass");
  // Sliders count shell minus mass, as the trace does: each mass sits at minus its slider along its axis.
  EXPECT_NEAR(s.primitives[1].pose.p[0], -0.1, 1e-15);
  EXPECT_NEAR(s.primitives[3].pose.p[1], 0.05, 1e-15);
  EXPECT_EQ(s.primitives[4].role, "shell");
  EXPECT_EQ(s.primitives[4].radius, 0.5);
  EXPECT_EQ(s.time, 1.5);
}

}  // namespace
}  // namespace gso
