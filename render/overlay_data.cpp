#include "render/overlay_data.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gso::render {

void thinSeries(const std::vector<double>& t, const std::vector<double>& v, size_t first, size_t last,
                size_t max_points, bool absolute, Series& out) {
  GSO_CHECK(first <= last && last < t.size() && t.size() == v.size() && max_points >= 2, "bad series range");
  out.t.clear();
  out.v.clear();
  const auto value = [&](size_t i) { return absolute ? std::abs(v[i]) : v[i]; };
  const size_t n = last - first + 1;
  if (n <= max_points) {
    for (size_t i = first; i <= last; ++i) {
      out.t.push_back(t[i]);
      out.v.push_back(value(i));
    }
    return;
  }
  const size_t buckets = max_points / 2;
  for (size_t b = 0; b < buckets; ++b) {
    const size_t lo = first + b * n / buckets, hi = first + (b + 1) * n / buckets;  // [lo, hi)
    size_t i_min = lo, i_max = lo;
    for (size_t i = lo + 1; i < hi; ++i) {
      if (value(i) < value(i_min)) i_min = i;
      if (value(i) > value(i_max)) i_max = i;
    }
    for (size_t i : {std::min(i_min, i_max), std::max(i_min, i_max)}) {
      out.t.push_back(t[i]);
      out.v.push_back(value(i));
    }
  }
}

}  // namespace gso::render
