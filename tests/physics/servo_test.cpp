#include "physics/servo.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace gso::physics {
namespace {

TEST(Servo, April2007IsClippedToKp) {
  ServoParams p;  // pid_2007_04, kp 150
  Servo s(p, 0.01);
  EXPECT_DOUBLE_EQ(s.step(10.0, 0.0, 0.0), 150.0);
  EXPECT_DOUBLE_EQ(s.step(-10.0, 0.0, 0.0), -150.0);
}

TEST(Servo, April2007ProportionalAndIntegral) {
  ServoParams p;
  Servo s(p, 0.01);
  // First step: e = 0.1, I = 0.05 * (1 * 0.1 - 0) = 0.005, D = 0 (no previous error).
  EXPECT_NEAR(s.step(0.1, 0.0, 0.0), 150.0 * (0.1 + 0.005), 1e-12);
  // Second step, same error: I = 0.005 + 0.05 * (0.1 - 0.005), D = 10 * 0 = 0.
  EXPECT_NEAR(s.step(0.1, 0.0, 0.0), 150.0 * (0.1 + 0.00975), 1e-12);
}

TEST(Servo, DisabledGivesNoForce) {
  ServoParams p;
  p.enabled = false;
  Servo s(p, 0.01);
  EXPECT_EQ(s.step(0.1, 0.0, 1.0), 0.0);
}

}  // namespace
}  // namespace gso::physics
