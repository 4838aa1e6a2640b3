// Coloured sensor noise as lpzrobots' ColorUniformNoise adds it to the controller's sensor values
// (docs/model.md §6): per channel an AR(1) process driven by uniform white noise,
//   m <- m + sqrt(tau) * U(-s, s) - tau * m,   returned value x + m.
// With Var U(-s, s) = s^2 / 3 the stationary variance is
//   Var m = tau s^2 / 3 / (1 - (1 - tau)^2) = s^2 / (3 (2 - tau)),  i.e. std = s / sqrt(3 (2 - tau)),
// independent of tau to first order (the sqrt(tau) gain compensates the longer memory), and the lag-k
// autocorrelation is (1 - tau)^k, a correlation time of about 1 / tau steps.
// Sphere (s = 0.05, tau = 0.25): std 0.0218. Dec-2006 barrel (s = 0.03, tau = 0.05): std 0.0124.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/rng.h"

namespace gso::control {

class ColoredUniformNoise {
 public:
  // channels >= 1; strength s >= 0 (same unit as the sensor); tau in (0, 1] (1 = white noise).
  // The generator owns its Rng, typically split from the run's. Throws UserError on bad values.
  ColoredUniformNoise(int channels, double strength, double tau, Rng rng);

  int channels() const { return static_cast<int>(state_.size()); }
  double strength() const { return strength_; }
  double tau() const { return tau_; }
  // Advances every channel by one step and writes out[i] = x[i] + m_i; out may alias x. No heap use.
  void apply(const double* x, double* out);
  // The current noise values m_i.
  const std::vector<double>& state() const { return state_; }
  // The stationary standard deviation s / sqrt(3 (2 - tau)) of each channel.
  double stationaryStd() const;
  // What |m_i| stays below at every step, for strength s and colour tau: s / sqrt(tau), the sum of sqrt(tau) s
  // (1 - tau)^k over all steps, approached only by a run of draws at the bound.
  static double bound(double strength, double tau) { return strength / std::sqrt(tau); }
  // The channels' values and the generator, for a run's checkpoint (core/state_io.h).
  void save(StateWriter& w) const {
    w.tag("noise");
    w.f64s(state_);
    rng_.save(w);
  }
  void load(StateReader& r) {
    r.tag("noise");
    std::vector<double> v = r.f64s();
    if (v.size() != state_.size())
      r.fail("noise of " + std::to_string(v.size()) + " channels, this run's " + std::to_string(state_.size()));
    rng_.load(r);
    state_ = std::move(v);
  }

 private:
  double strength_;
  double tau_;
  double sqrt_tau_;
  Rng rng_;
  std::vector<double> state_;
};

}  // namespace gso::control
