// The robot's state as a value: taken, put back into the same robot or another of the same model,
// written to bytes and read back, the steps after it are the steps after the state was taken, to the bit, for both
// robots and both integrators, while the masses move, the shell rolls and slips and the sliders hit their stops.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "physics/robot.h"
#include "physics/robot_probe.h"

namespace gso::physics {
namespace {

using ::testing::HasSubstr;

// Everything a step is seen by, as bits: the observation (pose, speeds, sliders, energies, contact) and the sensors.
std::vector<double> seen(const Robot& r) {
  const Observation o = r.observe();
  std::vector<double> v{o.time,
                        o.kinetic_energy,
                        o.potential_energy,
                        o.contact.normal_force,
                        o.contact.slip_power,
                        o.contact.slip_speed,
                        static_cast<double>(o.contact.sliding)};
  for (const auto* a : {&o.position, &o.velocity, &o.omega}) v.insert(v.end(), a->begin(), a->end());
  v.insert(v.end(), o.quaternion.begin(), o.quaternion.end());
  v.insert(v.end(), o.sliders.begin(), o.sliders.end());
  std::vector<double> x(static_cast<size_t>(r.numSensors()));
  r.sensors(x.data());
  v.insert(v.end(), x.begin(), x.end());
  return v;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A drive that moves the masses hard enough to roll, spin and hit the stops: each motor a sine at its own rate,
// set every second physics step (the scenes' control interval).
void drive(Robot& r, long long step) {
  std::vector<double> y(static_cast<size_t>(r.numMotors()));
  for (size_t i = 0; i < y.size(); ++i) y[i] = 1.2 * std::sin(0.7 * (1.0 + 0.4 * i) * r.dt() * step);
  if (step % 2 == 0) r.setMotors(y.data());
}

std::vector<std::vector<double>> run(Robot& r, long long from, long long steps) {
  std::vector<std::vector<double>> out;
  for (long long k = from; k < from + steps; ++k) {
    drive(r, k);
    r.step();
    out.push_back(seen(r));
  }
  return out;
}

class RobotStateTest : public ::testing::TestWithParam<std::tuple<std::string, Integrator>> {
 protected:
  RobotParams robot() const {
    RobotParams p;
    p.type = std::get<0>(GetParam());
    p.initial_orientation = InitialOrientation::Random;
    return p;
  }
  PhysicsParams physics() const {
    PhysicsParams p;
    p.integrator = std::get<1>(GetParam());
    p.contact.slip = 0.0;  // friction without slip: the predictor's contact rows, which read the last step's sliding
    return p;
  }
};

TEST_P(RobotStateTest, ARestoredRobotStepsAsTheOneNeverStopped) {
  Rng rng(7);
  Robot a(robot(), physics(), rng);
  run(a, 0, 700);
  const RobotState s = a.state();
  EXPECT_EQ(s, a.state()) << "taking the state changes nothing";
  EXPECT_EQ(s.step_count, 700);
  const auto unbroken = run(a, 700, 600);

  // Into another robot of the same model, built from another seed (another start), through the bytes.
  Rng other_rng(99);
  Robot b(robot(), physics(), other_rng);
  b.restore(RobotState::fromBytes(s.toBytes(), "the test's state"));
  EXPECT_EQ(b.state(), s);
  const auto branched = run(b, 700, 600);
  for (size_t k = 0; k < unbroken.size(); ++k) {
    ASSERT_TRUE(sameBits(unbroken[k], branched[k])) << "step " << 700 + k << " differs";
  }
  // Back into the first robot, after it ran on: the same steps again.
  a.restore(s);
  const auto again = run(a, 700, 600);
  for (size_t k = 0; k < unbroken.size(); ++k) ASSERT_TRUE(sameBits(unbroken[k], again[k])) << "step " << 700 + k;
  EXPECT_EQ(a.state(), b.state());
}

// Robots of one model (RobotModel) share it and nothing else: stepped in turns, each takes the steps it takes alone,
// and a copy made from the model and a state steps as the original, without building the model again.
TEST_P(RobotStateTest, RobotsOfOneModelShareNothingButTheModel) {
  const std::shared_ptr<const RobotModel> model = RobotModel::build(robot(), physics());
  Rng rng_a(7), rng_b(8), rng_c(8);
  Robot a(model, rng_a), b(model, rng_b);
  EXPECT_EQ(a.model(), model);
  EXPECT_EQ(&a.definition(), &model->definition());
  std::vector<std::vector<double>> seen_a, seen_b;
  for (long long k = 0; k < 500; ++k) {  // in turns
    drive(a, k);
    a.step();
    seen_a.push_back(seen(a));
    drive(b, k);
    b.step();
    seen_b.push_back(seen(b));
  }
  Rng rng_alone(7);
  Robot alone(robot(), physics(), rng_alone);  // its own model, stepped alone
  const auto alone_seen = run(alone, 0, 500);
  Robot c(model, rng_c);
  const auto c_seen = run(c, 0, 500);
  for (size_t k = 0; k < alone_seen.size(); ++k) {
    ASSERT_TRUE(sameBits(seen_a[k], alone_seen[k])) << "step " << k;
    ASSERT_TRUE(sameBits(seen_b[k], c_seen[k])) << "step " << k;
  }
  EXPECT_FALSE(sameBits(seen_a.back(), seen_b.back())) << "the two starts differ";

  Robot copy(a.model(), rng_c);
  copy.restore(a.state());
  const auto original = run(a, 500, 300);
  const auto copied = run(copy, 500, 300);
  for (size_t k = 0; k < original.size(); ++k) ASSERT_TRUE(sameBits(original[k], copied[k])) << "step " << 500 + k;
}

// On the slipping April-2007 contact (the slip's trapezoidal rule reads the velocity each kick starts from) a
// restored robot steps as the one never stopped, too.
TEST(RobotState, ARestoredRobotOnTheSlippingContactStepsAsTheOneNeverStopped) {
  RobotParams robot;
  robot.initial_orientation = InitialOrientation::Random;
  PhysicsParams physics;
  physics.contact.stiffness = 952.38;
  physics.contact.normal = NormalContact::SemiImplicit;
  physics.contact.damping = 19.29;
  physics.contact.slip = 0.11;
  physics.contact.rolling_friction = 0.0;
  ASSERT_EQ(physics.contact.slip_rule, SlipRule::Trapezoidal);
  Rng rng(3), other_rng(4);
  Robot a(robot, physics, rng);
  run(a, 0, 700);
  const RobotState s = a.state();
  const auto unbroken = run(a, 700, 600);
  Robot b(robot, physics, other_rng);
  b.restore(s);
  const auto restored = run(b, 700, 600);
  for (size_t k = 0; k < unbroken.size(); ++k) ASSERT_TRUE(sameBits(unbroken[k], restored[k])) << "step " << 700 + k;
  EXPECT_GT(a.observe().contact.slip_speed, 0.0) << "the contact slips";
}

INSTANTIATE_TEST_SUITE_P(BothRobotsBothIntegrators, RobotStateTest,
                         ::testing::Combine(::testing::Values("sphere", "barrel"),
                                            ::testing::Values(Integrator::Momentum, Integrator::Velocity)),
                         [](const auto& info) {
                           return std::get<0>(info.param) +
                                  (std::get<1>(info.param) == Integrator::Momentum ? "Momentum" : "Velocity");
                         });

TEST(RobotState, AStateOfAnotherRobotOrOfNoRobotIsRefusedByName) {
  Rng rng(1);
  RobotParams sphere, barrel;
  barrel.type = "barrel";
  Robot s(sphere, PhysicsParams(), rng), b(barrel, PhysicsParams(), rng);
  const RobotState before = s.state();
  try {
    s.restore(b.state());
    ADD_FAILURE() << "a Barrel's state restored into a Sphere";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a robot state of a barrel cannot be restored into this sphere"));
  }
  RobotState cut = s.state();
  cut.u.pop_back();
  try {
    s.restore(cut);
    ADD_FAILURE() << "a state of another shape restored";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("another shape (10 coordinates, 8 speeds, 3 servos; this one has 10, 9, 3)"));
  }
  EXPECT_EQ(s.state(), before) << "a refused state changes nothing";
  const std::string bytes = s.state().toBytes();
  for (const auto& [damaged, message] : std::vector<std::pair<std::string, std::string>>{
           {bytes.substr(0, bytes.size() - 3), "cut short"},
           {bytes + "x", "1 bytes more than the state holds"},
           {"gso-robot-state-0" + bytes.substr(17), "expected the field 'gso-robot-state-2'"},
           {std::string(), "cut short"}}) {
    try {
      RobotState::fromBytes(damaged, "'x.state'");
      ADD_FAILURE() << message;
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), HasSubstr("'x.state': " + message));
    }
  }
}

// The step counts its impulse solver's work (a solve that did not converge was recorded nowhere): a Sphere
// resting on the ground solves its contact, converged; in the air, with the masses at the centre, nothing is solved.
TEST(RobotState, AStepCountsItsImpulseSolversSweeps) {
  Rng rng(1);
  Robot r(RobotParams(), PhysicsParams(), rng);
  r.step();
  EXPECT_GE(r.contact().solver_sweeps, 1);
  EXPECT_TRUE(r.contact().solver_converged);
  RobotProbe(r).setShellPosition({0.0, 0.0, 5.0});
  r.step();
  EXPECT_EQ(r.contact().points, 0);
  EXPECT_EQ(r.contact().solver_sweeps, 0);
  EXPECT_TRUE(r.contact().solver_converged);
}

}  // namespace
}  // namespace gso::physics
