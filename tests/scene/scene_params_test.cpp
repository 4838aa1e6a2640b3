#include "scene/scene_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

namespace gso {
namespace {

const RobotTypes kRobots{"sphere", "barrel"};

// A value of the same type as `v` that differs from it and lies in range, from its description.
nlohmann::json otherValue(const nlohmann::json& leaf) {
  const nlohmann::json& v = leaf["value"];
  const std::string type = leaf["type"];
  if (type == "bool") return !v.get<bool>();
  if (type == "choice") {
    for (const auto& c : leaf["range"]) {
      if (c != v) return c;
    }
    return v;
  }
  if (type == "string") return v.get<std::string>() + "-x";
  auto between = [&](double x) {
    const double lo = leaf["range"][0].is_null() ? -1e9 : leaf["range"][0].get<double>();
    const double hi = leaf["range"][1].is_null() ? 1e9 : leaf["range"][1].get<double>();
    double y = x + 0.5 * (hi - x) * 0.01 + 1e-3;
    if (y > hi) y = x - 0.5 * (x - lo) * 0.01 - 1e-3;
    return std::max(lo, std::min(hi, y));
  };
  if (type == "int") {
    const long long x = v.get<long long>();
    const long long hi = leaf["range"][1].get<long long>();
    return x < hi ? x + 1 : x - 1;
  }
  if (type == "real_list") {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : v) out.push_back(between(x.get<double>()));
    return out;
  }
  return between(v.get<double>());
}

// Every key's default is the value its struct holds when freshly constructed: registration reads it from there
// and never writes it, so a second fresh struct, bound to a second table, holds the same values.
TEST(SceneParams, EveryRegisteredDefaultIsTheStructsDefault) {
  Scene loaded(kRobots);
  loadScene(loaded, "", {"physics.dt=0.005", "robot.type=barrel", "controller.type=homeokinetic"});
  Scene fresh(kRobots);
  const nlohmann::json described = loaded.table.describeJson();
  const nlohmann::json defaults = fresh.table.toJson();
  EXPECT_EQ(loaded.table.defaultsJson(), defaults);
  for (const std::string& key : loaded.table.keys()) {
    const auto ptr = nlohmann::json::json_pointer("/" + std::regex_replace(key, std::regex("\\."), "/"));
    EXPECT_EQ(described[ptr]["default"], defaults[ptr]) << key;
  }
  // And they are the structs' own initialisers, seen through the modules' types.
  EXPECT_EQ(fresh.params.physics.dt, physics::PhysicsParams{}.dt);
  EXPECT_EQ(fresh.params.controller.homeokinetic.xi2_avg_rate, control::HomeokineticParams{}.xi2_avg_rate);
  EXPECT_EQ(fresh.params.video.render.width, render::RenderParams{}.width);
  EXPECT_EQ(fresh.params.robot.servo.variant, physics::ServoParams{}.variant);
}

// scene -> struct -> meta.json (toJson) -> scene gives the same values, for a value of every key that differs
// from its default.
TEST(SceneParams, EveryKeyRoundTripsThroughTheMetadata) {
  Scene a(kRobots);
  const nlohmann::json described = a.table.describeJson();
  nlohmann::json changed = nlohmann::json::object();
  for (const std::string& key : a.table.keys()) {
    const auto ptr = nlohmann::json::json_pointer("/" + std::regex_replace(key, std::regex("\\."), "/"));
    changed[ptr] = otherValue(described[ptr]);
  }
  a.table.loadYamlString(changed.dump(), "changed");
  for (const std::string& key : a.table.keys()) EXPECT_FALSE(a.table.isDefault(key)) << key;

  Scene b(kRobots);
  b.table.loadYamlString(a.table.toJson().dump(), "meta.json");
  EXPECT_EQ(a.table.toJson(), b.table.toJson());
  EXPECT_EQ(b.params.robot.type, "barrel");
  EXPECT_EQ(b.params.physics.dt, a.params.physics.dt);
  EXPECT_EQ(b.params.controller.type, a.params.controller.type);
  EXPECT_EQ(b.params.video.render.camera.eye, a.params.video.render.camera.eye);
}

TEST(SceneParams, ChoicesAreParsedIntoEnums) {
  Scene s(kRobots);
  loadScene(s, "",
            {"robot.servo.variant=pid_2006", "controller.model_s=paper_s", "video.camera=top", "reward.type=spin",
             "physics.contact.rolling_axes=all", "video.codec=mp4v", "video.preset=veryfast"});
  EXPECT_EQ(s.params.robot.servo.variant, physics::ServoVariant::Pid2006);
  EXPECT_EQ(s.params.controller.homeokinetic.model_s, control::ModelSTerm::PaperS);
  EXPECT_EQ(s.params.video.render.camera.mode, render::CameraMode::Top);
  EXPECT_EQ(s.params.reward.type, control::RewardParams::Type::Spin);
  EXPECT_EQ(s.params.physics.contact.rolling_axes, physics::RollingAxes::All);
  EXPECT_EQ(s.params.video.encoder.codec, render::Codec::Mp4v);
  EXPECT_EQ(s.params.video.encoder.preset, "veryfast");
  EXPECT_EQ(s.table.toJson()["video"]["camera"], "top");
}

TEST(SceneParams, RobotTypesAreThoseGiven) {
  Scene s(RobotTypes{"sphere", "tripod"});
  EXPECT_NO_THROW(loadScene(s, "", {"robot.type=tripod"}));
  Scene t(kRobots);
  try {
    loadScene(t, "", {"robot.type=tripod"});
    FAIL() << "expected ParamError";
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "--set: key 'robot.type' = 'tripod' is not one of: sphere, barrel");
  }
}

// The controller's and the reward's numeric keys take their ranges from the modules' own table
// (control/params.h, limits), so the scene refuses at load what the controller would refuse later: a model clip of
// 0 was accepted here and refused at the run's start as "controller parameter model_clip". Every limit is a key
// with exactly its range, and the key's default lies inside it.
TEST(SceneParams, TheControllersKeysHaveTheControllersRanges) {
  Scene t(kRobots);
  try {
    loadScene(t, "", {"controller.model_clip=0"});
    FAIL() << "expected ParamError";
  } catch (const ParamError& e) {
    EXPECT_EQ(std::string(e.what()), "--set: key 'controller.model_clip' = 0 is out of range [1e-09, 10]");
  }
  Scene s(kRobots);
  const nlohmann::json params = s.table.describeJson();
  std::vector<control::Limit> limits;
  for (const auto& b : control::kRewardBounds) limits.push_back(b.limit);
  for (const auto& b : control::kHomeokineticBounds) limits.push_back(b.limit);
  for (const control::Limit& l : limits) {
    const std::string path = l.key;
    const nlohmann::json& key = params[path.substr(0, path.find('.'))][path.substr(path.find('.') + 1)];
    ASSERT_TRUE(key.contains("range")) << l.key;
    EXPECT_EQ(key["range"][0].get<double>(), l.lo) << l.key;
    EXPECT_EQ(key["range"][1].get<double>(), l.hi) << l.key;
    EXPECT_GE(key["default"].get<double>(), l.lo) << l.key;
    EXPECT_LE(key["default"].get<double>(), l.hi) << l.key;
  }
}

TEST(SceneParams, ListsTheControllerFieldsThatWereMissing) {
  Scene s(kRobots);
  for (const char* key : {"controller.xi2_avg_rate", "controller.xi2_avg_init", "controller.pinv_regularisation",
                          "video.supersample", "video.renderer"}) {
    EXPECT_TRUE(s.table.has(key)) << key;
  }
}

TEST(SceneParams, DefaultsAreTheOriginalExperiment) {
  Scene s(kRobots);
  loadScene(s, "", {});
  EXPECT_EQ(s.params.physics.dt, 0.01);
  EXPECT_EQ(s.params.physics.control_interval, 2);
  EXPECT_EQ(s.params.robot.range, 0.15);
  EXPECT_EQ(s.table.toJson()["robot"]["servo"]["variant"], "pid_2007_04");
  EXPECT_EQ(s.params.robot.servo.kp, 150.0);
  EXPECT_EQ(s.params.robot.slider_sign, physics::SliderSign::ShellMinusMass);
  EXPECT_EQ(s.params.robot.initial_orientation, physics::InitialOrientation::Identity);
  EXPECT_GT(s.table.keys().size(), 30u);
}

// The figure scenes run the paper's rewards with their constant, r = |v|/3 - 1 and r = |w_z|/3 - 1 (Sec. 5.1, 5.2),
// from the April-2007 program's start: upright, body axes on the world's, at rest in the centre, C = A = I, on the
// original's slider sign.
TEST(SceneParams, TheFigureScenesHaveThePapersRewardsAndTheProgramsStart) {
  const std::string dir = std::string(GSO_SOURCE_DIR) + "/scenes/";
  for (const char* name : {"sphere_unguided", "fig3_speed", "fig4_spin"}) {
    Scene s(kRobots);
    loadScene(s, dir + name + ".yaml", {});
    const SceneParams& p = s.params;
    EXPECT_EQ(p.robot.initial_orientation, physics::InitialOrientation::Identity) << name;
    EXPECT_EQ(p.robot.initial_position, (std::vector<double>{0.0, 0.0})) << name;
    EXPECT_EQ(p.robot.slider_sign, physics::SliderSign::ShellMinusMass) << name;
    EXPECT_EQ(p.controller.homeokinetic.cInit, 1.0) << name;
    EXPECT_EQ(p.reward.scale, 3.0) << name;
    EXPECT_EQ(p.reward.offset, 1.0) << name;
    EXPECT_FALSE(p.reward.squash) << name;
  }
  Scene speed(kRobots), spin(kRobots), none(kRobots);
  loadScene(speed, dir + "fig3_speed.yaml", {});
  loadScene(spin, dir + "fig4_spin.yaml", {});
  loadScene(none, dir + "sphere_unguided.yaml", {});
  EXPECT_EQ(speed.params.reward.type, control::RewardParams::Type::Speed);
  EXPECT_EQ(spin.params.reward.type, control::RewardParams::Type::Spin);
  EXPECT_EQ(none.params.reward.type, control::RewardParams::Type::None);
}

// The April-2007 contact as one named setup: the preset fills each of its keys that the scene does not set,
// a key set in the file or by --set wins, and meta.json's values load back to the same contact.
TEST(SceneParams, TheContactPresetFillsTheKeysTheSceneLeavesOpen) {
  Scene s(kRobots);
  loadScene(s, "", {"physics.contact.preset=ode_foam_2007_04", "physics.contact.friction=2"});
  const physics::ContactParams& c = s.params.physics.contact;
  EXPECT_NEAR(c.stiffness, 952.38, 0.01);  // ODE's erp / (dt cfm) at dt 0.01 s
  EXPECT_NEAR(c.damping, 9.762, 0.001);    // (1 - erp) / cfm
  EXPECT_DOUBLE_EQ(c.slip, 0.11);
  EXPECT_EQ(c.slip_rule, physics::SlipRule::Implicit) << "ODE's slip row";
  EXPECT_EQ(c.rolling_friction, 0.0);
  EXPECT_EQ(c.friction, 2.0) << "the explicit key wins";
  EXPECT_EQ(s.table.origin("physics.contact.slip"), "physics.contact.preset");
  EXPECT_EQ(s.table.origin("physics.contact.friction"), "--set");

  Scene b(kRobots);
  b.table.loadYamlString(s.table.toJson().dump(), "meta.json");
  EXPECT_EQ(b.table.toJson(), s.table.toJson());

  // The same contact as the continuous-time law it is at the program's step: ODE's row at dt 0.01 is the spring
  // at the step's start and the damper kd + k x 0.01.
  Scene law(kRobots);
  loadScene(law, "", {"physics.contact.preset=foam_2007_04"});
  const physics::ContactParams& l = law.params.physics.contact;
  EXPECT_EQ(l.normal, physics::NormalContact::SemiImplicit);
  EXPECT_EQ(c.normal, physics::NormalContact::Implicit);
  EXPECT_EQ(l.stiffness, c.stiffness);
  EXPECT_NEAR(l.damping, 9.762 + 9.524, 0.001);
  EXPECT_EQ(l.damping, c.damping + c.stiffness * 0.01) << "to the bit: the implicit row's damper at dt 0.01";
  EXPECT_EQ(l.slip, c.slip);
  EXPECT_EQ(l.slip_rule, physics::SlipRule::Trapezoidal) << "the slip's law to second order";
  EXPECT_EQ(l.friction, 1.6);
  EXPECT_EQ(l.rolling_friction, 0.0);

  Scene none(kRobots);
  loadScene(none, "", {});
  EXPECT_EQ(none.params.physics.contact.stiffness, physics::ContactParams{}.stiffness);
  EXPECT_EQ(none.params.physics.contact.slip, 0.0);
}

}  // namespace
}  // namespace gso
