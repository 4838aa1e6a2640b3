// The one random number generator of a run. It is seeded once from the scene's seed and passed
// explicitly to whoever needs randomness; there is no global RNG. Distributions are written here
// rather than taken from <random>, whose distributions are implementation-defined, so that a
// scene and a seed give the same numbers with any standard library.
#pragma once

#include <cstdint>
#include <random>
#include <sstream>
#include <string>

#include "core/state_io.h"

namespace gso {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  // An independent stream derived from this one (e.g. one per noise channel).
  Rng split() { return Rng(engine_()); }

  // The generator's whole state (std::mt19937_64's own text form), so a restored run draws the same numbers.
  void save(StateWriter& w) const {
    std::ostringstream text;
    text << engine_;
    w.tag("rng");
    w.text(text.str());
  }
  void load(StateReader& r) {
    r.tag("rng");
    std::istringstream text(r.text());
    std::mt19937_64 e;
    if (!(text >> e)) r.fail("a random generator's state that does not read");
    engine_ = e;
  }
  bool operator==(const Rng& o) const { return engine_ == o.engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace gso
