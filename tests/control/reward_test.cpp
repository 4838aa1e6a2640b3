#include "control/reward.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"

namespace gso::control {
namespace {

// All expected values are closed-form; 1e-12 only absorbs rounding in sqrt and tanh.
constexpr double kTol = 1e-12;

TEST(Reward, SpeedIsNormOfWorldVelocityScaledAndShifted) {
  RewardParams p;
  p.type = RewardParams::Type::Speed;   // paper Sec. 5.1: |v| / 3 - 1
  const double v[3] = {3.0, 0.0, 4.0};  // |v| = 5
  const double w[3] = {9.0, 9.0, 9.0};  // must not matter
  EXPECT_NEAR(reward(p, v, w), 5.0 / 3.0 - 1.0, kTol);
  const double v3[3] = {0.0, -3.0, 0.0};
  EXPECT_NEAR(reward(p, v3, w), 0.0, kTol);  // zero at the paper's "average" 3 m/s
}

TEST(Reward, April2007SpeedCodeSquashes) {
  RewardParams p{RewardParams::Type::Speed, 4.0, 1.0, true};  // tanh(|v| / 4 - 1)
  const double v[3] = {0.0, 8.0, 0.0};
  const double w[3] = {0.0, 0.0, 0.0};
  EXPECT_NEAR(reward(p, v, w), std::tanh(1.0), kTol);
}

TEST(Reward, SpinUsesOnlyAbsoluteVerticalAngularVelocity) {
  RewardParams p;
  p.type = RewardParams::Type::Spin;  // paper Sec. 5.2: |omega_z| / 3 - 1
  const double v[3] = {5.0, 5.0, 5.0};
  const double w[3] = {10.0, -10.0, -6.0};
  EXPECT_NEAR(reward(p, v, w), 1.0, kTol);
}

TEST(Reward, NoneIsZero) {
  RewardParams p;
  const double v[3] = {5.0, 5.0, 5.0};
  EXPECT_EQ(reward(p, v, v), 0.0);
}

TEST(Reward, ValidateNamesField) {
  RewardParams p;
  p.scale = 0.0;
  try {
    validate(p);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), "reward.scale = 0 is not in [1e-06, 1e+06]");
  }
}

TEST(RewardFactor, ThreeVariantsAtKnownPoints) {
  for (double r : {-2.0, -1.0, 0.0, 0.5, 1.0, 3.0}) {
    EXPECT_EQ(rewardFactor(RewardFactor::None, r), 1.0);
    EXPECT_NEAR(rewardFactor(RewardFactor::Paper, r), 1.0 - std::tanh(r), kTol);
    EXPECT_NEAR(rewardFactor(RewardFactor::Code099, r), 1.0 - 0.99 * std::tanh(r), kTol);
    EXPECT_NEAR(rewardFactor(RewardFactor::Code095Linear, r), 1.0 - 0.95 * r, kTol);
  }
  // r = 0 leaves learning unscaled in every variant.
  EXPECT_NEAR(rewardFactor(RewardFactor::Paper, 0.0), 1.0, kTol);
  // tanh(1) = 0.761594...: a rewarded behaviour learns about 4x slower (paper Sec. 5).
  EXPECT_NEAR(rewardFactor(RewardFactor::Paper, 1.0), 0.2384058440442351, kTol);
  // The code's 0.99 keeps the factor above 0.01 even for huge rewards; the paper's tends to 0.
  EXPECT_GT(rewardFactor(RewardFactor::Code099, 50.0), 0.0099);
  EXPECT_LT(rewardFactor(RewardFactor::Paper, 50.0), 1e-12);
}

}  // namespace
}  // namespace gso::control
