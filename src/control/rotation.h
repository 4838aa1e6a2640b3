// phi analysis of the controller matrix C (paper Sec. 4, Fig. 2): how close C is to a scaled rotation
// u * Rot(phi), and the angle phi followed over time. No code for this exists in lpzrobots; the 2x2
// formulas are the least-squares fit given in docs/model.md §5 (phi of C).
#pragma once

#include <Eigen/Core>

namespace gso::control {

struct RotationFit {
  // 2x2: the rotation angle in (-pi, pi]. 3x3: the angle of the nearest proper rotation in [0, pi]
  // (a 3D rotation angle has no sign without an axis convention, so it cannot wrap).
  double phi = 0.0;
  // Least-squares scale: C ~ u * R(phi).
  double u = 0.0;
  // ||C - u R||_F / ||u R||_F: the size of the non-rotational part relative to the rotational one
  // (0 for an exact scaled rotation; +inf if u = 0).
  double residual = 0.0;
  // Sign of det(C): -1 means C contains a reflection, and R is then the nearest proper rotation, not the
  // polar factor itself.
  int det_sign = 1;
};

// phi = atan2(C10 - C01, C00 + C11), u = 0.5 sqrt((C00 + C11)^2 + (C10 - C01)^2); the non-rotational part is
// 0.5 [[C00 - C11, C01 + C10], [C01 + C10, C11 - C00]], so residual = |(C00 - C11, C01 + C10)| / (2 u).
RotationFit fitRotation2(const Eigen::Matrix2d& C);

// Polar decomposition through the SVD C = U S V^T: R = U V^T (with the last singular direction flipped when
// det C < 0, giving the nearest proper rotation), u = tr(R^T C) / 3, and the angle from
// cos = (tr R - 1) / 2 and sin = |vee(R - R^T)| / 2 via atan2, which is the acos of the former but accurate
// near 0 and pi.
RotationFit fitRotation3(const Eigen::Matrix3d& C);

// Follows a wrapped angle over time and removes the 2 pi jumps: each new sample is moved by a multiple of
// 2 pi to lie within pi of the previous unwrapped value. Assumes |change per sample| < pi.
class PhiUnwrapper {
 public:
  // Returns the unwrapped angle; the first sample is returned unchanged.
  double update(double phi_wrapped);
  double value() const { return unwrapped_; }
  void reset() {
    started_ = false;
    unwrapped_ = 0.0;
  }
  bool started() const { return started_; }
  void restore(bool started, double unwrapped) {
    started_ = started;
    unwrapped_ = unwrapped;
  }

 private:
  bool started_ = false;
  double unwrapped_ = 0.0;
};

}  // namespace gso::control
