// The April-2007 Sphere in gso, through the manoeuvres of manoeuvres.h, beside gso_ode_2007: the scene keys
// physics.contact.preset = ode_foam_2007_04 and the April servo (the defaults), at physics.dt (0.01 s unless an
// override sets it; the targets change every 0.02 s at any step). The masses are welded by stops at the centre
// (robot.range 0, servo off). Extra key=value overrides, as --set takes them, follow.
//   usage: gso_bench_ode_check [coast|sine|all] [phases] [key=value ...]
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "manoeuvres.h"
#include "physics/robot.h"
#include "physics/robot_definition.h"
#include "physics/robot_probe.h"
#include "scene/scene_params.h"

namespace {

using namespace ode_check;

class GsoSphere : public Engine {
 public:
  explicit GsoSphere(std::vector<std::string> overrides) : overrides_(std::move(overrides)) {}

  void reset(bool fixed_masses) override {
    std::vector<std::string> o{"physics.contact.preset=ode_foam_2007_04"};
    if (fixed_masses) {
      o.push_back("robot.range=0");
      o.push_back("robot.servo.enabled=false");
    }
    o.insert(o.end(), overrides_.begin(), overrides_.end());
    scene_ = std::make_unique<gso::Scene>(gso::physics::robotTypes());
    gso::loadScene(*scene_, "", o);
    gso::Rng rng(0);
    robot_ = std::make_unique<gso::physics::Robot>(scene_->params.robot, scene_->params.physics, rng);
    setTargets({0, 0, 0});
  }

  void setRolling(double speed) override {
    gso::physics::RobotProbe(*robot_).setShellVelocity({speed, 0, 0}, {0, speed / kRadius, 0});
  }

  void setTargets(const std::array<double, 3>& t) override {
    double y[3];
    const double travel = scene_->params.robot.range * scene_->params.robot.diameter;
    for (int i = 0; i < 3; ++i) y[i] = travel > 0 ? t[i] / travel : 0.0;
    robot_->setMotors(y);
  }

  double dt() const override { return scene_->params.physics.dt; }

  StepState step() override {
    robot_->step();
    const gso::physics::Observation o = robot_->observe();
    StepState s;
    s.velocity = o.velocity;
    s.omega = o.omega;
    s.energy = o.energy();
    s.touching = o.contact.points > 0;
    s.slip_speed = o.contact.slip_speed;
    s.slip_power = o.contact.slip_power;
    return s;
  }

 private:
  std::vector<std::string> overrides_;
  std::unique_ptr<gso::Scene> scene_;
  std::unique_ptr<gso::physics::Robot> robot_;
};

}  // namespace

int main(int argc, char** argv) {
  Selection selection;
  if (!parseSelection(argc, argv, "gso_bench_ode_check", selection)) return 2;
  try {
    GsoSphere sphere(std::vector<std::string>(argv + std::min(argc, 3), argv + argc));
    runSelection(sphere, selection, "gso");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gso_bench_ode_check: %s\n", e.what());
    return 2;
  }
  return 0;
}
