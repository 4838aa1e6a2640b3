#include "control/reward.h"

#include <cmath>
#include <string>

#include "control/limits.h"
#include "core/norm3.h"

namespace gso::control {

void validate(const RewardParams& p) {
  for (const auto& b : kRewardBounds) requireWithin(b.value(p), b.limit);
}

double reward(const RewardParams& p, const double v_world[3], const double omega_world[3]) {
  double r = 0.0;
  switch (p.type) {
    case RewardParams::Type::None:
      return 0.0;
    case RewardParams::Type::Speed:
      r = norm3(v_world) / p.scale - p.offset;
      break;
    case RewardParams::Type::Spin:
      r = std::fabs(omega_world[2]) / p.scale - p.offset;
      break;
  }
  return p.squash ? std::tanh(r) : r;
}

double rewardFactor(RewardFactor f, double r) {
  switch (f) {
    case RewardFactor::None:
      return 1.0;
    case RewardFactor::Paper:
      return 1.0 - std::tanh(r);
    case RewardFactor::Code099:
      return 1.0 - 0.99 * std::tanh(r);
    case RewardFactor::Code095Linear:
      return 1.0 - 0.95 * r;
  }
  return 1.0;
}

}  // namespace gso::control
