#include "scene/scene_params.h"

#include <gtest/gtest.h>

namespace gso {
namespace {

TEST(SceneParams, RoundTripsThroughItsJson) {
  Scene a;
  loadScene(a, "", {"robot.type=barrel", "physics.contact.friction=0.7", "controller.phase=[0.5, 1.5]",
                    "duration=2m", "seed=99"});
  Scene b;
  registerSceneParams(b.table, b.params);
  b.table.loadYamlString(a.table.toJson().dump(), "json");
  EXPECT_EQ(a.table.toJson(), b.table.toJson());
  EXPECT_EQ(b.params.robot.type, "barrel");
  EXPECT_EQ(b.params.physics.contact.friction, 0.7);
  EXPECT_EQ(b.params.duration, 120.0);
  EXPECT_EQ(b.params.seed, 99);
  EXPECT_EQ(b.params.controller.phase, (std::vector<double>{0.5, 1.5}));
}

TEST(SceneParams, DefaultsAreTheOriginalExperiment) {
  Scene s;
  loadScene(s, "", {});
  EXPECT_EQ(s.params.physics.dt, 0.01);
  EXPECT_EQ(s.params.physics.control_interval, 2);
  EXPECT_EQ(s.params.robot.range, 0.15);
  EXPECT_EQ(s.params.robot.servo.variant, "pid_2007_04");
  EXPECT_EQ(s.params.robot.servo.kp, 150.0);
  EXPECT_GT(s.table.keys().size(), 30u);
}

}  // namespace
}  // namespace gso
