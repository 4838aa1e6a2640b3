// |v| of a 3-vector, written once: the speed reward, the trace's speed column and the run summary all take it.
#pragma once

#include <cmath>

namespace gso {

inline double norm3(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace gso
