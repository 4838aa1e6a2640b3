#include "control/noise.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace gso::control {

ColoredUniformNoise::ColoredUniformNoise(int channels, double strength, double tau, Rng rng)
    : strength_(strength), tau_(tau), sqrt_tau_(std::sqrt(tau)), rng_(rng) {
  if (channels < 1) {
    throw UserError("noise channels = " + std::to_string(channels) + " is invalid: must be >= 1");
  }
  if (!(strength >= 0.0) || !std::isfinite(strength)) {
    throw UserError("noise.strength = " + std::to_string(strength) + " is invalid: must be finite and >= 0");
  }
  if (!(tau > 0.0 && tau <= 1.0)) {
    throw UserError("noise.tau = " + std::to_string(tau) + " is invalid: must be in (0, 1]");
  }
  state_.assign(static_cast<size_t>(channels), 0.0);
}

void ColoredUniformNoise::apply(const double* x, double* out) {
  for (size_t i = 0; i < state_.size(); ++i) {
    double& m = state_[i];
    m += sqrt_tau_ * rng_.uniform(-strength_, strength_) - tau_ * m;
    out[i] = x[i] + m;
  }
}

double ColoredUniformNoise::stationaryStd() const { return strength_ / std::sqrt(3.0 * (2.0 - tau_)); }

}  // namespace gso::control
