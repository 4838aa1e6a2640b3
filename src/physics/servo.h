// The PID servo of one slider, stepped once per physics step with the force held over the step (zero-order
// hold), as the original framework did. The laws are continuous in time (params.h, docs/model.md §2): the
// leaky integral is advanced exactly for an error held over the step, the derivative is the error's change
// over the step divided by the step, so the servo is the same device at any dt.
#pragma once

#include "physics/params.h"

namespace gso::physics {

class Servo {
 public:
  Servo(const ServoParams& params, double dt);
  // Force [N] along the slider for target and current position [m] and velocity [m/s].
  double step(double target, double position, double velocity);
  void reset();

 private:
  ServoVariant variant_;
  double kp_, max_force_, ki_, kd_, dt_;
  double leak_;  // 1 - exp(-dt / integral_time): the leaky integral's step toward ki e
  bool enabled_;
  double integral_ = 0.0;
  double last_error_ = 0.0;
  bool first_ = true;
};

}  // namespace gso::physics
