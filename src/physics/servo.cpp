#include "physics/servo.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gso::physics {

Servo::Servo(const ServoParams& p, double dt)
    : variant_(p.variant),
      kp_(p.kp),
      max_force_(p.max_force),
      ki_(p.ki),
      kd_(p.kd),
      dt_(dt),
      leak_(-std::expm1(-dt / p.integral_time)),
      enabled_(p.enabled),
      kick_time_(p.kick_time) {}

void Servo::reset() {
  integral_ = 0.0;
  last_error_ = 0.0;
  first_ = true;
  ramp_left_ = 0.0;
}

// Moves the derivative's view of the target toward `target`: a new target starts a ramp of kick_time from
// where the view is; a ramp that ends within this step lands on the target exactly (so that with kick_time
// <= dt the view is the target itself, the per-step law).
double Servo::derivativeTarget(double target) {
  if (first_) {
    derivative_target_ = last_target_ = target;
    return target;
  }
  if (target != last_target_) {
    last_target_ = target;
    ramp_left_ = kick_time_;
    ramp_rate_ = kick_time_ > 0 ? (target - derivative_target_) / kick_time_ : 0.0;
  }
  if (ramp_left_ <= dt_ * (1 + 1e-9)) {  // the tolerance: kick_time need not be a whole number of steps in binary
    derivative_target_ = target;
    ramp_left_ = 0.0;
  } else {
    derivative_target_ += ramp_rate_ * dt_;
    ramp_left_ -= dt_;
  }
  return derivative_target_;
}

double Servo::step(double target, double position, double velocity) {
  if (!enabled_) return 0.0;
  const double e = target - position;
  const double e_d = derivativeTarget(target) - position;
  // The derivative of the first step has no previous error; the original starts from e_{-1} = 0,
  // which kicks the mass at t = 0. Starting from e_{-1} = e_0 avoids that kick.
  const double de_dt = first_ ? 0.0 : (e_d - last_error_) / dt_;
  first_ = false;
  last_error_ = e_d;
  switch (variant_) {
    case ServoVariant::Pid2006: {
      integral_ += leak_ * (ki_ * e - integral_);
      return kp_ * (e + integral_ - kd_ * velocity);
    }
    case ServoVariant::Pid2007April: {
      integral_ += leak_ * (ki_ * e - integral_);
      return std::clamp(kp_ * (e + integral_ + kd_ * de_dt), -max_force_, max_force_);
    }
    case ServoVariant::Pid2007July: {
      integral_ = std::clamp(integral_ + dt_ * ki_ * e, -0.5, 0.5);
      const double d = std::clamp(kd_ * de_dt, -0.9, 0.9);
      return std::clamp(kp_ * (e + integral_ + d), -max_force_, max_force_);
    }
  }
  GSO_CHECK(false, "unhandled servo variant");
}

}  // namespace gso::physics
