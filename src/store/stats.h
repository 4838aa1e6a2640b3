// Statistics for comparing guided and unguided runs: Welch's t-test and Hedges' g with a confidence interval.
#pragma once

#include <vector>

namespace gso::store {

struct SampleStats {
  long long n = 0;
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation (n - 1)
};
SampleStats describe(const std::vector<double>& x);
// The median: the middle value, the mean of the two middle ones for an even count; NaN for none.
double median(std::vector<double> x);

struct Comparison {
  SampleStats a, b;                  // a: guided, b: unguided
  double ratio = 0.0;                // mean(a) / mean(b)
  double t = 0.0;                    // Welch's t statistic
  double df = 0.0;                   // Welch-Satterthwaite degrees of freedom
  double p = 1.0;                    // two-sided p-value
  double hedges_g = 0.0;             // standardised mean difference with small-sample correction
  double g_low = 0.0, g_high = 0.0;  // 95 % confidence interval of g (normal approximation of its SE)
};
// Requires at least two samples in each group (else t, p and g are NaN).
Comparison compare(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace gso::store
