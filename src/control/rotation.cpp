#include "control/rotation.h"

#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace gso::control {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

RotationFit fitRotation2(const Eigen::Matrix2d& C) {
  RotationFit f;
  const double p = C(0, 0) + C(1, 1);
  const double q = C(1, 0) - C(0, 1);
  f.phi = std::atan2(q, p);
  f.u = 0.5 * std::sqrt(p * p + q * q);
  const double a = C(0, 0) - C(1, 1);
  const double c = C(0, 1) + C(1, 0);
  f.residual = f.u > 0.0 ? std::sqrt(a * a + c * c) / (2.0 * f.u) : std::numeric_limits<double>::infinity();
  f.det_sign = C.determinant() < 0.0 ? -1 : 1;
  return f;
}

RotationFit fitRotation3(const Eigen::Matrix3d& C) {
  RotationFit f;
  // Fixed-size two-sided Jacobi SVD: no heap use, converged to machine precision. A square matrix needs no
  // QR preconditioner.
  Eigen::JacobiSVD<Eigen::Matrix3d, Eigen::NoQRPreconditioner> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  f.det_sign = C.determinant() < 0.0 ? -1 : 1;
  if ((U * V.transpose()).determinant() < 0.0) {
    // Flip the direction of the smallest singular value (Eigen sorts them descending): the nearest rotation
    // in SO(3) (Kabsch).
    U.col(2) = -U.col(2);
  }
  const Eigen::Matrix3d R = U * V.transpose();
  // The least-squares scale; equals the mean singular value (the last one negated after a flip).
  f.u = (R.transpose() * C).trace() / 3.0;
  const double cos_phi = 0.5 * (R.trace() - 1.0);
  const Eigen::Vector3d w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  f.phi = std::atan2(0.5 * w.norm(), cos_phi);
  const double rot_norm = std::fabs(f.u) * std::sqrt(3.0);
  f.residual = rot_norm > 0.0 ? (C - f.u * R).norm() / rot_norm : std::numeric_limits<double>::infinity();
  return f;
}

double PhiUnwrapper::update(double phi_wrapped) {
  if (!started_) {
    started_ = true;
    unwrapped_ = phi_wrapped;
    return unwrapped_;
  }
  // Offset the raw sample rather than accumulate differences, so no rounding error builds up.
  unwrapped_ = phi_wrapped + 2.0 * kPi * std::round((unwrapped_ - phi_wrapped) / (2.0 * kPi));
  return unwrapped_;
}

}  // namespace gso::control
