#include "run/loop.h"

#include <fmt/format.h>

#include "control/homeokinetic.h"
#include "control/open_loop.h"
#include "core/error.h"

namespace gso::run {

namespace {

Rng splitFrom(Rng& master) { return master.split(); }

void requireOnePerMotor(const std::vector<double>& v, const char* key, int motors, const std::string& robot) {
  if (static_cast<int>(v.size()) != motors) {
    throw UserError(fmt::format("{} has {} entries but the {} has {} motors", key, v.size(), robot, motors));
  }
}

}  // namespace

Streams::Streams(long long seed) : robot(0), controller(0), noise(0) {
  Rng master(static_cast<std::uint64_t>(seed));
  robot = splitFrom(master);
  controller = splitFrom(master);
  noise = splitFrom(master);
}

std::unique_ptr<control::Controller> makeController(const SceneParams& p, int sensors, int motors, Rng rng) {
  const control::ControllerParams& c = p.controller;
  switch (c.type) {
    case control::ControllerType::Constant:
      requireOnePerMotor(c.motors, "controller.motors", motors, p.robot.type);
      return std::make_unique<control::ConstantController>(sensors, c.motors);
    case control::ControllerType::Sine:
      requireOnePerMotor(c.amplitude, "controller.amplitude", motors, p.robot.type);
      requireOnePerMotor(c.frequency, "controller.frequency", motors, p.robot.type);
      requireOnePerMotor(c.phase, "controller.phase", motors, p.robot.type);
      return std::make_unique<control::SineController>(sensors, c.amplitude, c.frequency, c.phase);
    case control::ControllerType::Homeokinetic: {
      // The factor in force: the chosen form of guidance when there is a reward, none without one.
      control::HomeokineticParams h = c.homeokinetic;
      h.reward_factor =
          p.reward.type == control::RewardParams::Type::None ? control::RewardFactor::None : c.reward_factor;
      return std::make_unique<control::Homeokinetic>(sensors, motors, h, rng);
    }
  }
  GSO_CHECK(false, "unhandled controller type");
}

}  // namespace gso::run
