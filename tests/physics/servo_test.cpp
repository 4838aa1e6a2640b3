#include "physics/servo.h"

#include <gtest/gtest.h>

#include <cmath>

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

// The same device at any step: the leaky integral under a held error follows ki e (1 - exp(-t / tau)), and the
// derivative of a ramp is kd times its slope, whatever dt.
TEST(Servo, LawsAreContinuousInTime) {
  for (double dt : {0.01, 0.002, 0.0005}) {
    ServoParams p;
    p.max_force = 1e9;
    Servo s(p, dt);
    const double e = 0.01;
    double f = 0.0;
    const int steps = static_cast<int>(std::lround(0.3 / dt));
    for (int k = 0; k < steps; ++k) f = s.step(e, 0.0, 0.0);
    const double integral = p.ki * e * (1 - std::exp(-0.3 / p.integral_time));
    EXPECT_NEAR(f, p.kp * (e + integral), 1e-9) << "dt " << dt;

    const double slope = 0.2;  // [m/s] the error grows at this rate
    ServoParams no_integral = p;
    no_integral.ki = 0.0;
    Servo d(no_integral, dt);
    d.step(0.0, 0.0, 0.0);
    const double f1 = d.step(slope * dt, 0.0, 0.0);
    EXPECT_NEAR(f1, p.kp * (slope * dt + p.kd * slope), 1e-9) << "dt " << dt;
  }
}

TEST(Servo, TheAprilLawAtTheReferenceStepIsTheOriginalPerStepLaw) {
  ServoParams p;
  // The original: I += 0.05 (KI e - I) and D = 10 (e_k - e_{k-1}) per 0.01-s step.
  EXPECT_NEAR(-std::expm1(-0.01 / p.integral_time), 0.05, 1e-15);
  EXPECT_NEAR(p.kd / 0.01, 10.0, 1e-12);
}

TEST(Servo, DisabledGivesNoForce) {
  ServoParams p;
  p.enabled = false;
  Servo s(p, 0.01);
  EXPECT_EQ(s.step(0.1, 0.0, 1.0), 0.0);
}

}  // namespace
}  // namespace gso::physics
