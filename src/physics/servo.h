// Discrete PID servo of one slider, stepped once per physics step with the force held over the step
// (zero-order hold), as the original framework did (docs/model.md §2).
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
  double kp_, ki_, kd_, dt_;
  bool enabled_;
  double integral_ = 0.0;
  double last_error_ = 0.0;
  bool first_ = true;
};

}  // namespace gso::physics
