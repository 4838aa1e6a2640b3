// Velocity-level impulses for the contacts (normal and tangential friction) and for the sliders' joint stops,
// solved together by projected block Gauss-Seidel (the approach of ODE, the original engine).
// Pure linear algebra: the caller supplies the Delassus matrix W = J M^-1 J^T, the unconstrained
// velocities v* = J u*, and the bounds; this returns the impulses lambda.
#pragma once

#include <Eigen/Dense>

namespace gso::physics {

constexpr int kMaxImpulseRows = 12;
using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxImpulseRows, 1>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxImpulseRows, kMaxImpulseRows>;

struct ImpulseBlock {
  enum class Kind {
    // two rows (tangential x, y): want v + compliance lambda = 0 (0: no slip; > 0: ODE's force-dependent slip),
    // |lambda| <= bound (= mu N dt), or <= mu lambda_n
    Friction,
    UpperLimit,  // one row: want v <= target, lambda <= 0, lambda != 0 only where v = target
    LowerLimit,  // one row: want v >= target, lambda >= 0
    Normal,      // one row, a compliant contact: v + compliance lambda = target where lambda > 0, lambda >= 0
    Equality,    // one row: want v = target, lambda free (a slider welded where its two stops meet)
  };
  Kind kind;
  int row;        // first row of the block
  double bound;   // Friction: radius of the friction disc [N s] when normal_row < 0
  double target;  // limits, Equality: velocity bound [m/s]; Normal: the velocity the spring-damper asks for [m/s]
  // Normal: [m/s per N s], the implicit spring-damper's softness; Friction: the force-dependent slip
  // (slip / step: the point creeps at slip x tangential force inside the cone)
  double compliance = 0.0;
  int normal_row = -1;  // Friction: the row of its contact's normal impulse, whose mu times bounds it
  double mu = 0.0;      // Friction with normal_row: the Coulomb coefficient
};

struct ImpulseProblem {
  RowMatrix W;
  RowVector v;  // unconstrained velocities of the rows
  int num_blocks = 0;
  ImpulseBlock blocks[kMaxImpulseRows];
};

// What a solve did: its sweeps, and whether the last changed no impulse by more than the tolerance (else it stopped
// at max_sweeps, the impulses as far as they went).
struct ImpulseSolve {
  int sweeps = 0;
  bool converged = true;
};

// lambda is resized to the problem's rows.
ImpulseSolve solveImpulses(const ImpulseProblem& problem, RowVector& lambda, int max_sweeps = 50,
                           double tolerance = 1e-12);

}  // namespace gso::physics
