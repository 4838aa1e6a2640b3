#include "control/rotation.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace gso::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Closed-form fits of exact inputs: only rounding error, a few ulps of O(1) values.
constexpr double kTol = 1e-12;
// The 3x3 fit goes through an iterative SVD, converged to about machine precision times a small factor.
constexpr double kSvdTol = 1e-10;

Eigen::Matrix2d rot2(double phi) {
  Eigen::Matrix2d R;
  R << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
  return R;
}

TEST(Rotation2, RecoversScaledRotation) {
  for (double phi : {0.0, 0.3, -1.2, 2.9, -3.1, kPi}) {
    const RotationFit f = fitRotation2(0.7 * rot2(phi));
    EXPECT_NEAR(std::remainder(f.phi - phi, 2 * kPi), 0.0, kTol) << phi;
    EXPECT_NEAR(f.u, 0.7, kTol);
    EXPECT_NEAR(f.residual, 0.0, kTol);
    EXPECT_EQ(f.det_sign, 1);
  }
}

TEST(Rotation2, ResidualIsRelativeFrobeniusNormOfNonRotationalPart) {
  // N = [[a, c], [c, -a]] is orthogonal (Frobenius) to every scaled rotation, so it is the whole residual.
  const double a = 0.1, c = -0.05, u = 0.5;
  Eigen::Matrix2d N;
  N << a, c, c, -a;
  const RotationFit f = fitRotation2(u * rot2(0.8) + N);
  EXPECT_NEAR(f.phi, 0.8, kTol);
  EXPECT_NEAR(f.u, u, kTol);
  EXPECT_NEAR(f.residual, N.norm() / (u * std::sqrt(2.0)), kTol);
}

TEST(Rotation2, ReflectionHasNegativeDeterminant) {
  Eigen::Matrix2d F;
  F << 1, 0, 0, -1;
  EXPECT_EQ(fitRotation2(F * rot2(0.4)).det_sign, -1);
}

TEST(Rotation3, RecoversAngleOfScaledRotation) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double angle : {0.0, 1e-4, 0.7, 2.0, kPi - 1e-4}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const RotationFit f = fitRotation3(1.3 * R);
    EXPECT_NEAR(f.phi, angle, kSvdTol) << angle;
    EXPECT_NEAR(f.u, 1.3, kSvdTol);
    EXPECT_NEAR(f.residual, 0.0, kSvdTol);
    EXPECT_EQ(f.det_sign, 1);
  }
}

TEST(Rotation3, PolarFactorOfNonOrthogonalMatrix) {
  // C = R P with P symmetric positive definite: the polar factor is exactly R.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Matrix3d P;
  P << 1.2, 0.1, 0.0, 0.1, 0.9, 0.05, 0.0, 0.05, 1.0;
  const RotationFit f = fitRotation3(R * P);
  EXPECT_NEAR(f.phi, 1.1, kSvdTol);
  EXPECT_NEAR(f.u, P.trace() / 3.0, kSvdTol);  // tr(R^T R P) / 3
  EXPECT_GT(f.residual, 0.0);
}

TEST(Rotation3, ReflectionReportedAndNearestRotationUsed) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // Reflection through the x-y plane composed with R; singular values all 1, det -1.
  const Eigen::Matrix3d C = Eigen::Vector3d(1, 1, -1).asDiagonal() * R;
  const RotationFit f = fitRotation3(C);
  EXPECT_EQ(f.det_sign, -1);
  EXPECT_TRUE(std::isfinite(f.phi));
  EXPECT_GE(f.phi, 0.0);
  EXPECT_LE(f.phi, kPi);
  // The nearest rotation differs from C by a rank-one flip: u = (1 + 1 - 1) / 3.
  EXPECT_NEAR(f.u, 1.0 / 3.0, kSvdTol);
}

TEST(PhiUnwrapper, UnwrapsAcrossPlusMinusPi) {
  PhiUnwrapper up;
  // A steady sweep over three turns in either direction; each sample is wrapped to (-pi, pi].
  for (double dir : {1.0, -1.0}) {
    up.reset();
    for (int k = 0; k < 200; ++k) {
      const double phi = dir * (2.8 + 0.1 * k);
      const double wrapped = std::atan2(std::sin(phi), std::cos(phi));
      // Exact multiples of 2 pi are added, so only the atan2 rounding of the input remains.
      EXPECT_NEAR(up.update(wrapped), phi, 1e-12) << k;
    }
  }
}

TEST(PhiUnwrapper, FirstSampleAndSmallSteps) {
  PhiUnwrapper up;
  EXPECT_EQ(up.update(-3.0), -3.0);
  EXPECT_NEAR(up.update(3.0), -3.0 - (2 * kPi - 6.0), 1e-12);  // crossing -pi downwards
  EXPECT_NEAR(up.update(-3.0), -3.0, 1e-12);                   // and back
}

}  // namespace
}  // namespace gso::control
