// Rewards for guided self-organisation (paper Sec. 5) and the factor by which a reward scales the
// controller's learning (Eq. 12). Rewards are pure functions of robot observables in world
// coordinates, so they can be evaluated, logged and tested without a physics engine.
#pragma once

#include "control/params.h"

namespace gso::control {

// Throws UserError naming the field if a value is out of range.
void validate(const RewardParams& p);

// The reward for the current robot state. v_world [m/s] and omega_world [rad/s] are world-frame
// vectors with z vertical. Returns 0 for Type::None.
double reward(const RewardParams& p, const double v_world[3], const double omega_world[3]);

double rewardFactor(RewardFactor f, double r);

}  // namespace gso::control
