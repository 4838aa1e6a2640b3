// Open-loop controllers for calibration, demos and tests: they ignore sensors and reward.
#pragma once

#include <vector>

#include "control/controller.h"

namespace gso::control {

// y = motors, held.
class ConstantController final : public Controller {
 public:
  ConstantController(int num_sensors, std::vector<double> motors);
  int numSensors() const override { return num_sensors_; }
  int numMotors() const override { return static_cast<int>(motors_.size()); }
  void step(double t, const double* x, double r, double* y) override;

 private:
  int num_sensors_;
  std::vector<double> motors_;
};

// y_i = amplitude_i * sin(2 pi frequency_i t + phase_i), clipped to [-1, 1].
class SineController final : public Controller {
 public:
  SineController(int num_sensors, std::vector<double> amplitude, std::vector<double> frequency_hz,
                 std::vector<double> phase_rad);
  int numSensors() const override { return num_sensors_; }
  int numMotors() const override { return static_cast<int>(amplitude_.size()); }
  void step(double t, const double* x, double r, double* y) override;

 private:
  int num_sensors_;
  std::vector<double> amplitude_, frequency_, phase_;
};

}  // namespace gso::control
