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
      integral_rule_(p.integral_rule),
      leak_(-std::expm1(-dt / p.integral_time)),
      enabled_(p.enabled),
      kick_time_(p.kick_time) {
  // dI/dt = (ki e(t) - I) / tau with e(t) running linearly from e0 to e over the step h: I+ = a I + ki ((1 - c) e
  // + (c - a) e0), a = exp(-h / tau), c = (tau / h)(1 - a). The weights sum to 1 - a, the held error's.
  const double c = p.integral_time / dt * leak_;
  w_end_ = 1.0 - c;
  w_start_ = c - (1.0 - leak_);
}

double Servo::leakyIntegral(double e0, double e) const {
  if (integral_rule_ == IntegralRule::Held) return s_.integral + leak_ * (ki_ * e - s_.integral);
  return (1.0 - leak_) * s_.integral + ki_ * (w_end_ * e + w_start_ * e0);
}

bool ServoState::operator==(const ServoState& o) const {
  return integral == o.integral && last_error == o.last_error && first == o.first && last_target == o.last_target &&
         derivative_target == o.derivative_target && ramp_rate == o.ramp_rate && ramp_left == o.ramp_left &&
         last_position == o.last_position;
}

// Moves the derivative's view of the target toward `target`: a new target starts a ramp of kick_time from
// where the view is; a ramp that ends within this step lands on the target exactly (so that with kick_time
// <= dt the view is the target itself, the per-step law).
double Servo::derivativeTarget(double target) {
  if (s_.first) {
    s_.derivative_target = s_.last_target = target;
    return target;
  }
  if (target != s_.last_target) {
    s_.last_target = target;
    s_.ramp_left = kick_time_;
    s_.ramp_rate = kick_time_ > 0 ? (target - s_.derivative_target) / kick_time_ : 0.0;
  }
  if (s_.ramp_left <= dt_ * (1 + 1e-9)) {  // the tolerance: kick_time need not be a whole number of steps in binary
    s_.derivative_target = target;
    s_.ramp_left = 0.0;
  } else {
    s_.derivative_target += s_.ramp_rate * dt_;
    s_.ramp_left -= dt_;
  }
  return s_.derivative_target;
}

double Servo::step(double target, double position, double velocity) {
  if (!enabled_) return 0.0;
  const double e = target - position;
  // The integral's error at the step's start: the last position under this step's target (the target is held
  // between control steps, so it is the same over the whole step).
  const double e0 = s_.first ? e : target - s_.last_position;
  s_.last_position = position;
  const double e_d = derivativeTarget(target) - position;
  // The derivative of the first step has no previous error; the original starts from e_{-1} = 0,
  // which kicks the mass at t = 0. Starting from e_{-1} = e_0 avoids that kick.
  const double de_dt = s_.first ? 0.0 : (e_d - s_.last_error) / dt_;
  s_.first = false;
  s_.last_error = e_d;
  switch (variant_) {
    case ServoVariant::Pid2006: {
      s_.integral = leakyIntegral(e0, e);
      return kp_ * (e + s_.integral - kd_ * velocity);
    }
    case ServoVariant::Pid2007April: {
      s_.integral = leakyIntegral(e0, e);
      return std::clamp(kp_ * (e + s_.integral + kd_ * de_dt), -max_force_, max_force_);
    }
    case ServoVariant::Pid2007July: {
      const double e_step = integral_rule_ == IntegralRule::Held ? e : 0.5 * (e0 + e);
      s_.integral = std::clamp(s_.integral + dt_ * ki_ * e_step, -0.5, 0.5);
      const double d = std::clamp(kd_ * de_dt, -0.9, 0.9);
      return std::clamp(kp_ * (e + s_.integral + d), -max_force_, max_force_);
    }
  }
  GSO_CHECK(false, "unhandled servo variant");
}

}  // namespace gso::physics
