#include "control/noise.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"

namespace gso::control {
namespace {

struct Moments {
  double std;
  double lag1;
};

Moments measure(double s, double tau, int samples, int channel_count, int channel) {
  ColoredUniformNoise noise(channel_count, s, tau, Rng(12345));
  std::vector<double> zero(static_cast<size_t>(channel_count), 0.0), out(zero.size());
  // Burn-in: the process starts at 0 and forgets it like (1 - tau)^k; 2000 steps is > 100 correlation times.
  for (int k = 0; k < 2000; ++k) noise.apply(zero.data(), out.data());
  std::vector<double> m(static_cast<size_t>(samples));
  for (auto& v : m) {
    noise.apply(zero.data(), out.data());
    v = out[static_cast<size_t>(channel)];
  }
  double mean = 0;
  for (double v : m) mean += v;
  mean /= samples;
  double var = 0, cov = 0;
  for (size_t k = 0; k < m.size(); ++k) {
    var += (m[k] - mean) * (m[k] - mean);
    if (k > 0) cov += (m[k] - mean) * (m[k - 1] - mean);
  }
  return {std::sqrt(var / samples), cov / var};
}

// 2e5 samples of an AR(1) with rho = 1 - tau. The sample variance has relative standard error
// sqrt(2 (1 + rho^2) / (N (1 - rho^2))): 0.006 for tau = 0.25 and 0.014 for tau = 0.05, i.e. 0.3% and 0.7% on
// the std. The lag-1 estimate has standard error about sqrt((1 - rho^2) / N) <= 0.0015. Tolerances are ~5
// standard errors (3% on the std, 0.008 on the correlation), so a wrong formula (e.g. tau instead of
// sqrt(tau), which changes the std by a factor sqrt(tau)) fails clearly while the seeded run cannot flake.
TEST(ColoredUniformNoise, StationaryStdAndLag1CorrelationMatchFormulas) {
  const int N = 200000;
  for (double tau : {0.25, 0.05, 1.0}) {
    const double s = 0.05;
    const Moments mo = measure(s, tau, N, 3, 1);
    const double expected_std = s / std::sqrt(3.0 * (2.0 - tau));
    EXPECT_NEAR(mo.std / expected_std, 1.0, 0.03) << "tau " << tau;
    EXPECT_NEAR(mo.lag1, 1.0 - tau, 0.008) << "tau " << tau;
  }
}

TEST(ColoredUniformNoise, StationaryStdOfPaperSettings) {
  // docs/model.md §6: sphere s = 0.05, tau = 0.25 -> about 0.022; barrel s = 0.03, tau = 0.05 -> about
  // 0.012.
  EXPECT_NEAR(ColoredUniformNoise(3, 0.05, 0.25, Rng(1)).stationaryStd(), 0.0218, 1e-4);
  EXPECT_NEAR(ColoredUniformNoise(2, 0.03, 0.05, Rng(1)).stationaryStd(), 0.0124, 1e-4);
}

TEST(ColoredUniformNoise, AddsToInputAndIsDeterministic) {
  ColoredUniformNoise a(2, 0.1, 0.5, Rng(7)), b(2, 0.1, 0.5, Rng(7));
  double x[2] = {1.0, -2.0};
  for (int k = 0; k < 100; ++k) {
    double ya[2], yb[2];
    a.apply(x, ya);
    b.apply(x, yb);
    EXPECT_EQ(ya[0], yb[0]);
    EXPECT_EQ(ya[1], yb[1]);
    EXPECT_EQ(ya[0], x[0] + a.state()[0]);
  }
  // In place works as documented.
  a.apply(x, x);
  EXPECT_EQ(x[1], -2.0 + a.state()[1]);
}

TEST(ColoredUniformNoise, RejectsBadTau) {
  try {
    ColoredUniformNoise(1, 0.1, 0.0, Rng(1));
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("noise.tau"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gso::control
