// The PID servo of one slider, stepped once per physics step with the force held over the step (zero-order
// hold), as the original framework did. The laws are continuous in time (params.h, docs/model.md §2): the
// integral is advanced exactly for the error linear over the step (or, with IntegralRule::Held, held at its end
// value, the original's per-step law), the derivative is the error's change over the step divided by the step,
// and a target jump enters the derivative as a ramp over the servo's kick_time (params.h), so the servo is the
// same device at any dt.
#pragma once

#include "physics/params.h"

namespace gso::physics {

// What a servo remembers from one step to the next: everything its next force depends on besides its parameters
// and the slider (part of RobotState).
struct ServoState {
  double integral = 0.0;
  double last_error = 0.0;
  bool first = true;
  double last_target = 0.0;
  double derivative_target = 0.0;
  double ramp_rate = 0.0;      // [m/s]
  double ramp_left = 0.0;      // [s]
  double last_position = 0.0;  // [m] the slider's position at the last step: where the integral's error starts
  bool operator==(const ServoState& o) const;
};

class Servo {
 public:
  Servo(const ServoParams& params, double dt);
  // Force [N] along the slider for target and current position [m] and velocity [m/s].
  double step(double target, double position, double velocity);
  const ServoState& state() const { return s_; }
  void restore(const ServoState& s) { s_ = s; }

 private:
  double derivativeTarget(double target);
  // The leaky integral's step for the error e0 at the step's start and e at its end.
  double leakyIntegral(double e0, double e) const;

  ServoVariant variant_;
  double kp_, max_force_, ki_, kd_, dt_;
  IntegralRule integral_rule_;
  double leak_;  // 1 - exp(-dt / integral_time): the leaky integral's step toward ki e
  // The leaky integral's step for an error linear over the step: I+ = (1 - leak) I + ki (w_end_ e + w_start_ e0).
  double w_end_, w_start_;
  bool enabled_;
  double kick_time_;
  // last_error: of the error as the derivative sees it. derivative_target: the target as the derivative sees it,
  // following each new target in a ramp of kick_time.
  ServoState s_;
};

}  // namespace gso::physics
