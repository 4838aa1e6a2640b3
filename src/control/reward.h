// Rewards for guided self-organisation (paper Sec. 5) and the factor by which a reward scales the
// controller's learning (Eq. 12). Rewards are pure functions of robot observables in world
// coordinates, so they can be evaluated, logged and tested without a physics engine.
#pragma once

namespace gso::control {

struct RewardParams {
  enum class Type {
    None,   // no guidance: r = 0 (paper Sec. 4 and the unrewarded runs of Sec. 5)
    Speed,  // Sec. 5.1: r = |v| / scale - offset, v the shell's linear velocity [m/s]
    Spin,   // Sec. 5.2: r = |omega_z| / scale - offset, omega_z the world-vertical angular velocity [rad/s]
  };
  Type type = Type::None;
  // Divisor of the observable [m/s or rad/s], > 0. Paper: 3 for both rewards. The April-2007 speed code
  // used 4 (with squash = true).
  double scale = 3.0;
  // Subtracted after scaling (dimensionless). Paper and code: 1, so that r is about 0 at typical speeds.
  double offset = 1.0;
  // Extra tanh around the reward, as in the April-2007 speed code (reinforcement/main.cpp:
  // tanh(|v|/4 - 1)). Paper: false.
  bool squash = false;
};

// Throws UserError naming the field if a value is out of range.
void validate(const RewardParams& p);

// The reward for the current robot state. v_world [m/s] and omega_world [rad/s] are world-frame
// vectors with z vertical. Returns 0 for Type::None.
double reward(const RewardParams& p, const double v_world[3], const double omega_world[3]);

// How a reward r scales the controller's C/h update (Eq. 12 multiplies the time-loop error E).
enum class RewardFactor {
  None,           // no guidance: factor 1 whatever r is (the controller then ignores r)
  Paper,          // Eq. 12: 1 - tanh(r), in (0, 2)
  Code099,        // HEAD InvertMotorNStep::setReinforcement: 1 - 0.99 tanh(r), in (0.01, 1.99), never 0
  Code095Linear,  // the header comment of the same file: 1 - 0.95 r, for r already squashed to [-1, 1]
};

double rewardFactor(RewardFactor f, double r);

}  // namespace gso::control
