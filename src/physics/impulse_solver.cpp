#include "physics/impulse_solver.h"

#include <algorithm>
#include <cmath>

namespace gso::physics {

ImpulseSolve solveImpulses(const ImpulseProblem& p, RowVector& lambda, int max_sweeps, double tolerance) {
  const int n = static_cast<int>(p.v.size());
  lambda.setZero(n);
  int sweep = 0;
  for (; sweep < max_sweeps; ++sweep) {
    double change = 0.0;
    for (int k = 0; k < p.num_blocks; ++k) {
      const ImpulseBlock& b = p.blocks[k];
      if (b.kind == ImpulseBlock::Kind::Friction) {
        const int r = b.row;
        const Eigen::Vector2d residual =
            p.v.segment<2>(r) + p.W.middleRows<2>(r) * lambda + b.compliance * lambda.segment<2>(r);
        const Eigen::Matrix2d Wii = p.W.block<2, 2>(r, r) + b.compliance * Eigen::Matrix2d::Identity();
        const Eigen::Vector2d old = lambda.segment<2>(r);
        Eigen::Vector2d next = old - Wii.ldlt().solve(residual);
        const double bound = b.normal_row >= 0 ? b.mu * lambda[b.normal_row] : b.bound;
        const double norm = next.norm();
        if (norm > bound) next *= norm > 0.0 ? bound / norm : 0.0;  // project onto the friction disc
        lambda.segment<2>(r) = next;
        change = std::max(change, (next - old).cwiseAbs().maxCoeff());
      } else if (b.kind == ImpulseBlock::Kind::Normal) {
        const int r = b.row;
        const double residual = p.v[r] + p.W.row(r).dot(lambda) + b.compliance * lambda[r] - b.target;
        const double old = lambda[r];
        const double next = std::max(0.0, old - residual / (p.W(r, r) + b.compliance));
        lambda[r] = next;
        change = std::max(change, std::abs(next - old));
      } else {
        const int r = b.row;
        const double residual = p.v[r] + p.W.row(r).dot(lambda) - b.target;
        const double old = lambda[r];
        double next = old - residual / p.W(r, r);
        if (b.kind == ImpulseBlock::Kind::UpperLimit) next = std::min(0.0, next);
        if (b.kind == ImpulseBlock::Kind::LowerLimit) next = std::max(0.0, next);
        lambda[r] = next;
        change = std::max(change, std::abs(next - old));
      }
    }
    if (change <= tolerance) return {sweep + 1, true};
  }
  return {sweep, false};
}

}  // namespace gso::physics
