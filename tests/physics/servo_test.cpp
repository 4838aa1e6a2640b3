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

    // A target that moves at a steady rate: once the derivative's view of it has caught up (a few kick_times),
    // D is kd times the slope.
    const double slope = 0.2;  // [m/s] the error grows at this rate
    ServoParams no_integral = p;
    no_integral.ki = 0.0;
    Servo d(no_integral, dt);
    double target = 0.0, f1 = 0.0;
    for (int k = 0; k <= static_cast<int>(std::lround(0.3 / dt)); ++k) {
      f1 = d.step(target, 0.0, 0.0);
      target += slope * dt;
    }
    EXPECT_NEAR(f1, p.kp * (target - slope * dt + p.kd * slope), 1e-6) << "dt " << dt;
  }
}

// The kick of a new target: at any step the derivative acts for kick_time with the force it had in the
// original's one 0.01-s step, clipped alike, so the impulse it gives is the same. Without the ramp (kick_time
// 0) the force is ~ 1/dt and its clipped impulse shrinks with dt: 1.2 N s beyond the proportional part at
// 0.01, 0.3 at 0.0025.
TEST(Servo, ATargetJumpKicksAlikeAtAnyStep) {
  auto impulse = [](double dt, double kick_time) {
    ServoParams p;
    p.ki = 0.0;
    p.kick_time = kick_time;
    Servo s(p, dt);
    s.step(0.0, 0.0, 0.0);
    double total = 0.0;
    for (int k = 0; k < static_cast<int>(std::lround(0.02 / dt)); ++k) total += s.step(0.2, 0.0, 0.0) * dt;
    return total - 150.0 * 0.2 * 0.02;  // without the proportional part
  };
  // 0.2 m: kd/0.01 s * 0.2 m = 2 m beyond the clip of 1 m at kp: the kick is clipped at 150 N for 0.01 s.
  const double reference = impulse(0.01, 0.01);
  EXPECT_NEAR(reference, (150.0 - 150.0 * 0.2) * 0.01, 1e-12);
  for (double dt : {0.005, 0.0025, 0.001}) {
    EXPECT_NEAR(impulse(dt, 0.01), reference, 1e-9) << "dt " << dt;
    EXPECT_NEAR(impulse(dt, 0.0), reference * dt / 0.01, 1e-9) << "dt " << dt;
  }
  // An unclipped kick of a small jump is the same impulse either way: kp kd times the jump.
  ServoParams p;
  p.ki = 0.0;
  Servo s(p, 0.0025);
  s.step(0.0, 0.0, 0.0);
  double total = 0.0;
  for (int k = 0; k < 8; ++k) total += s.step(0.001, 0.0, 0.0) * 0.0025;
  EXPECT_NEAR(total - 150.0 * 0.001 * 0.02, 150.0 * 0.1 * 0.001, 1e-12);
}

TEST(Servo, TheAprilLawAtTheReferenceStepIsTheOriginalPerStepLaw) {
  ServoParams p;
  // The original: I += 0.05 (KI e - I) and D = 10 (e_k - e_{k-1}) per 0.01-s step.
  EXPECT_NEAR(-std::expm1(-0.01 / p.integral_time), 0.05, 1e-15);
  EXPECT_NEAR(p.kd / 0.01, 10.0, 1e-12);
  // With the error held over the step, the integral is that recursion, step by step.
  p.integral_rule = IntegralRule::Held;
  Servo s(p, 0.01);
  double integral = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double position = 0.1 * std::sin(0.3 * k);
    s.step(0.05, position, 0.0);
    integral += 0.05 * (p.ki * (0.05 - position) - integral);
    EXPECT_NEAR(s.state().integral, integral, 1e-15) << "step " << k;
  }
}

// The leaky integral of an error that changes within the step: the slider swinging as A sin(w t) about a target 0
// (w: a Sphere rolling at 4 m/s, 1.3 turns a second), against the exact solution of dI/dt = (ki e - I) / tau from
// I(0) = 0. Taking the error linear over the step (the default) is second order in the step; holding it at the
// step's end value, the original's per-step law, first order. Measured: at 1 s the linear rule errs by 2.3e-5, 5.7e-6
// and 1.4e-6 m at dt 0.01, 0.005 and 0.0025, the held one by 1.35e-3, 6.8e-4 and 3.4e-4 m.
TEST(Servo, TheIntegralIsSecondOrderInTheStep) {
  const double amplitude = 0.1, w = 2 * M_PI * 1.3, t_end = 1.0;
  const ServoParams defaults;
  const double tau = defaults.integral_time, wt = w * tau;
  const double exact = -defaults.ki * amplitude / (1 + wt * wt) *
                       (std::sin(w * t_end) - wt * std::cos(w * t_end) + wt * std::exp(-t_end / tau));
  const auto error = [&](IntegralRule rule, double dt) {
    ServoParams p;
    p.integral_rule = rule;
    Servo s(p, dt);
    const int steps = static_cast<int>(std::lround(t_end / dt));
    for (int k = 0; k <= steps; ++k) s.step(0.0, amplitude * std::sin(w * k * dt), 0.0);
    return std::abs(s.state().integral - exact);
  };
  for (double dt : {0.01, 0.005}) {
    const double linear = error(IntegralRule::Linear, dt), finer = error(IntegralRule::Linear, dt / 2);
    EXPECT_GT(linear / finer, 3.5) << "dt " << dt << ": " << linear << " then " << finer;
    EXPECT_LT(linear, 3e-5) << "dt " << dt;
    const double held = error(IntegralRule::Held, dt), held_finer = error(IntegralRule::Held, dt / 2);
    EXPECT_NEAR(held / held_finer, 2.0, 0.1) << "dt " << dt;
    EXPECT_GT(held, 50 * linear) << "dt " << dt;
  }
}

TEST(Servo, DisabledGivesNoForce) {
  ServoParams p;
  p.enabled = false;
  Servo s(p, 0.01);
  EXPECT_EQ(s.step(0.1, 0.0, 1.0), 0.0);
}

}  // namespace
}  // namespace gso::physics
