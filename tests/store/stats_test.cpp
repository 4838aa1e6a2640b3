#include "store/stats.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gso::store {
namespace {

TEST(Stats, WelchMatchesAWorkedExample) {
  // Reference values computed independently in Python from the formulas, with the p-value by Simpson
  // integration of the t density (200000 panels): t = 2.455356, df = 24.988529, p = 0.0213780; Hedges' g (Cohen's
  // d on the pooled std, times 1 - 3 / (4 (na + nb) - 9)) 0.872338 with the 95 % interval [0.123395, 1.621281].
  const std::vector<double> a{27.5, 21.0, 19.0, 23.6, 17.0, 17.9, 16.9, 20.1, 21.9, 22.6, 23.1, 19.6, 19.0, 21.7, 21.4};
  const std::vector<double> b{27.1, 22.0, 20.8, 23.4, 23.4, 23.5, 25.8, 22.0, 24.8, 20.2, 21.9, 22.1, 22.9, 20.5, 24.4};
  const Comparison c = compare(b, a);
  EXPECT_NEAR(c.t, 2.455356398286006, 1e-12);
  EXPECT_NEAR(c.df, 24.98852929023142, 1e-10);
  EXPECT_NEAR(c.p, 0.02137800146288835, 1e-8);  // the quadrature is good to ~1e-10
  EXPECT_NEAR(c.hedges_g, 0.8723377855497632, 1e-12);
  EXPECT_NEAR(c.g_low, 0.12339499931174125, 1e-12);
  EXPECT_NEAR(c.g_high, 1.6212805717877852, 1e-12);
}

TEST(Stats, TheMedianOfAnEvenCountIsTheMeanOfItsMiddleTwo) {
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(Stats, DescribeUsesTheSampleStd) {
  const SampleStats s = describe({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, 1.2909944487358056, 1e-15);
}

// Groups without spread (a degenerate controller: every run the same value) have no Welch test; it is undefined
// (NaN), and never an exception from the t distribution (it threw "degrees of freedom is -nan").
TEST(Stats, GroupsWithoutSpreadHaveNoTest) {
  const Comparison same = compare({1.0, 1.0, 1.0}, {1.0, 1.0, 1.0});
  EXPECT_DOUBLE_EQ(same.ratio, 1.0);
  EXPECT_TRUE(std::isnan(same.p));
  EXPECT_TRUE(std::isnan(same.hedges_g));
  const Comparison apart = compare({2.0, 2.0}, {1.0, 1.0});
  EXPECT_DOUBLE_EQ(apart.ratio, 2.0);
  EXPECT_TRUE(std::isnan(apart.t));
  EXPECT_TRUE(std::isnan(apart.p)) << "so a criterion p < max_p is not met";
  const Comparison one_sided = compare({2.0, 2.0, 2.0}, {1.0, 1.5, 0.5});
  EXPECT_TRUE(std::isfinite(one_sided.p)) << "one group's spread is enough";
}

}  // namespace
}  // namespace gso::store
