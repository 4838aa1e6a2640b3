#include "physics/impulse_solver.h"

#include <gtest/gtest.h>

namespace gso::physics {
namespace {

ImpulseProblem frictionProblem(double bound) {
  ImpulseProblem p;
  p.W.resize(2, 2);
  p.W << 2.0, 0.5, 0.5, 1.0;
  p.v.resize(2);
  p.v << 0.3, -0.2;
  p.num_blocks = 1;
  p.blocks[0] = ImpulseBlock{ImpulseBlock::Kind::Friction, 0, bound, 0.0};
  return p;
}

TEST(ImpulseSolver, StickingFrictionCancelsTheSlip) {
  const ImpulseProblem p = frictionProblem(10.0);
  RowVector lambda;
  solveImpulses(p, lambda);
  const RowVector after = p.v + p.W * lambda;
  // Inside the cone the block solve is exact: only round-off remains.
  EXPECT_NEAR(after[0], 0.0, 1e-14);
  EXPECT_NEAR(after[1], 0.0, 1e-14);
}

TEST(ImpulseSolver, SlidingFrictionStaysOnTheCone) {
  const ImpulseProblem p = frictionProblem(0.05);
  RowVector lambda;
  solveImpulses(p, lambda);
  EXPECT_NEAR(lambda.norm(), 0.05, 1e-14);
  // The impulse opposes the slip: it removes kinetic energy (v . lambda < 0).
  EXPECT_LT(p.v.dot(lambda), 0.0);
}

TEST(ImpulseSolver, LimitIsOneSidedAndCoupled) {
  ImpulseProblem p;
  p.W.resize(3, 3);
  p.W << 2.0, 0.5, 0.3, 0.5, 1.0, 0.2, 0.3, 0.2, 1.5;
  p.v.resize(3);
  p.v << 0.3, -0.2, 0.8;
  p.num_blocks = 2;
  p.blocks[0] = ImpulseBlock{ImpulseBlock::Kind::Friction, 0, 10.0, 0.0};
  p.blocks[1] = ImpulseBlock{ImpulseBlock::Kind::UpperLimit, 2, 0.0, 0.5};
  RowVector lambda;
  const ImpulseSolve solve = solveImpulses(p, lambda);
  const RowVector after = p.v + p.W * lambda;
  EXPECT_LT(solve.sweeps, 50);
  EXPECT_TRUE(solve.converged);
  RowVector cut;
  const ImpulseSolve stopped = solveImpulses(p, cut, 1);
  EXPECT_EQ(stopped.sweeps, 1);
  EXPECT_FALSE(stopped.converged) << "one sweep does not reach the tolerance";
  EXPECT_LE(lambda[2], 0.0);
  // Converged to the solver's 1e-12 tolerance on the impulses; the velocities follow within W's norm of that.
  EXPECT_NEAR(after[2], 0.5, 1e-10);
  EXPECT_NEAR(after[0], 0.0, 1e-10);
  EXPECT_NEAR(after[1], 0.0, 1e-10);

  // A limit that does not bind gets no impulse.
  p.blocks[1].target = 5.0;
  solveImpulses(p, lambda);
  EXPECT_EQ(lambda[2], 0.0);
}

}  // namespace
}  // namespace gso::physics
