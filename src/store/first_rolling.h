// Metric::FirstRolling, measured one control step at a time: the start of the first whole kRollingWindow-s window
// (from t = 0) whose mean |v| exceeds kRollingSpeed. The one rule for gso's runs (run/run.cpp) and for any loop
// that measures the same thing beside them (bench/ode_check/ode_closed_loop.cpp).
#pragma once

#include <cmath>
#include <optional>

#include "core/state_io.h"
#include "store/metrics.h"

namespace gso::store {

class FirstRolling {
 public:
  // One control step at time t [s] with the centre's speed |v| [m/s].
  void add(double t, double speed) {
    const long long window = static_cast<long long>(std::floor(t / kRollingWindow + 1e-9));
    if (window != window_) {
      close();
      window_ = window;
      sum_ = 0.0;
      steps_ = 0;
    }
    sum_ += speed;
    ++steps_;
  }
  // At the end of a run at `end_time` [s]: the last window counts only when whole. None when no window rolled.
  std::optional<double> result(double end_time) {
    if ((window_ + 1) * kRollingWindow <= end_time + 1e-9) close();
    if (first_ < 0) return std::nullopt;
    return first_;
  }

  void save(StateWriter& w) const {
    w.tag("first_rolling");
    w.i64(window_);
    w.i64(steps_);
    w.f64(sum_);
    w.f64(first_);
  }
  void load(StateReader& r) {
    r.tag("first_rolling");
    window_ = r.i64();
    steps_ = r.i64();
    sum_ = r.f64();
    first_ = r.f64();
  }

 private:
  void close() {
    if (first_ < 0 && steps_ > 0 && sum_ / steps_ > kRollingSpeed)
      first_ = static_cast<double>(window_) * kRollingWindow;
  }
  long long window_ = 0;  // the current window's index
  long long steps_ = 0;   // its control steps so far
  double sum_ = 0.0;      // [m/s] |v| summed over them
  double first_ = -1.0;   // [s] none yet
};

}  // namespace gso::store
