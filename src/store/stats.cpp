#include "store/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/students_t.hpp>

namespace gso::store {

double median(std::vector<double> x) {
  if (x.empty()) return std::nan("");
  std::sort(x.begin(), x.end());
  const size_t n = x.size();
  return n % 2 == 1 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

SampleStats describe(const std::vector<double>& x) {
  SampleStats s;
  s.n = static_cast<long long>(x.size());
  if (x.empty()) return s;
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  double ss = 0.0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / static_cast<double>(s.n - 1)) : 0.0;
  return s;
}

Comparison compare(const std::vector<double>& a, const std::vector<double>& b) {
  Comparison c;
  c.a = describe(a);
  c.b = describe(b);
  c.ratio = c.b.mean != 0.0 ? c.a.mean / c.b.mean : std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (c.a.n < 2 || c.b.n < 2) {
    c.t = c.df = c.p = c.hedges_g = c.g_low = c.g_high = nan;
    return c;
  }
  const double na = static_cast<double>(c.a.n), nb = static_cast<double>(c.b.n);
  const double va = c.a.std * c.a.std / na, vb = c.b.std * c.b.std / nb;
  // Two groups without spread (every run the same value, as a degenerate controller gives): Welch's test and the
  // effect size are undefined, not a certainty either way.
  if (!(va + vb > 0.0)) {
    c.t = c.df = c.p = c.hedges_g = c.g_low = c.g_high = nan;
    return c;
  }
  c.t = (c.a.mean - c.b.mean) / std::sqrt(va + vb);
  c.df = (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1));
  const boost::math::students_t dist(c.df);
  c.p = 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(c.t)));
  // Hedges' g: Cohen's d on the pooled std, times the correction J = 1 - 3 / (4 (na + nb) - 9); its standard
  // error sqrt((na + nb) / (na nb) + g^2 / (2 (na + nb))) (Hedges & Olkin 1985).
  const double pooled = std::sqrt(((na - 1) * c.a.std * c.a.std + (nb - 1) * c.b.std * c.b.std) / (na + nb - 2));
  const double d = (c.a.mean - c.b.mean) / pooled;
  c.hedges_g = d * (1.0 - 3.0 / (4.0 * (na + nb) - 9.0));
  const double se = std::sqrt((na + nb) / (na * nb) + c.hedges_g * c.hedges_g / (2.0 * (na + nb)));
  c.g_low = c.hedges_g - 1.959963984540054 * se;
  c.g_high = c.hedges_g + 1.959963984540054 * se;
  return c;
}

}  // namespace gso::store
