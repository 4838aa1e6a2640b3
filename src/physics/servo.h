// Discrete PID servo of one slider, stepped once per physics step with the force held over the step
// (zero-order hold), as the original framework did (lpzrobots-facts §1.2).
#pragma once

#include "physics/params.h"

namespace gso::physics {

class Servo {
 public:
  enum class Variant { Pid2006, Pid2007April, Pid2007July };
  // Throws UserError for an unknown variant name.
  static Variant parseVariant(const std::string& name);

  Servo(const ServoParams& params, double dt);
  // Force [N] along the slider for target and current position [m] and velocity [m/s].
  double step(double target, double position, double velocity);
  void reset();

 private:
  Variant variant_;
  double kp_, ki_, kd_, dt_;
  bool enabled_;
  double integral_ = 0.0;
  double last_error_ = 0.0;
  bool first_ = true;
};

}  // namespace gso::physics
