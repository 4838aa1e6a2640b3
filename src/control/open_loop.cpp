#include "control/open_loop.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gso::control {

ConstantController::ConstantController(int num_sensors, std::vector<double> motors)
    : num_sensors_(num_sensors), motors_(std::move(motors)) {
  GSO_CHECK(!motors_.empty(), "a controller needs at least one motor");
}

void ConstantController::step(double, const double*, double, double* y) {
  for (size_t i = 0; i < motors_.size(); ++i) y[i] = std::clamp(motors_[i], -1.0, 1.0);
}

SineController::SineController(int num_sensors, std::vector<double> amplitude, std::vector<double> frequency_hz,
                               std::vector<double> phase_rad)
    : num_sensors_(num_sensors),
      amplitude_(std::move(amplitude)),
      frequency_(std::move(frequency_hz)),
      phase_(std::move(phase_rad)) {
  GSO_CHECK(!amplitude_.empty(), "a controller needs at least one motor");
  GSO_CHECK(frequency_.size() == amplitude_.size() && phase_.size() == amplitude_.size(),
            "sine parameters must have one entry per motor");
}

void SineController::step(double t, const double*, double, double* y) {
  for (size_t i = 0; i < amplitude_.size(); ++i) {
    y[i] = std::clamp(amplitude_[i] * std::sin(2.0 * M_PI * frequency_[i] * t + phase_[i]), -1.0, 1.0);
  }
}

}  // namespace gso::control
