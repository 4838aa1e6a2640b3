// Which way a positive motor moves a mass, pinned by its physical effect on the paper's sensors
// (docs/model.md §1, "Which way a positive motor moves a mass"). In the original a slider joined the shell (ODE's
// body 1) to its mass (body 2), so the servo drove (shell - mass) . axis to y * range * d: a positive motor puts the
// mass on the negative side of its axis, that side turns down under gravity, and the axis's sensor rises. The
// controller's start C = A = I assumes exactly that response. (The sensor dips by about 0.04 first: the servo's push
// on the mass pushes the shell the other way, and the ground's friction turns that into a brief roll backwards.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "physics/robot.h"
#include "physics/robot_probe.h"

namespace gso::physics {
namespace {

using Quaternion = std::array<double, 4>;  // (w, x, y, z), body to world

Quaternion multiply(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

Quaternion about(int axis, double angle) {
  Quaternion q{std::cos(angle / 2), 0, 0, 0};
  q[1 + axis] = std::sin(angle / 2);
  return q;
}

struct Response {
  double sensor_at_1_5s = 0.0;  // x_axis after 1.5 s
  double highest = -2.0, lowest = 2.0;
  double slider = 0.0;  // [m] the slider's position after 1.5 s, shell minus mass
};

// The robot at rest, turned to `start` (its resting orientation unless given), holding motor `axis` at y for 1.5 s.
Response hold(const std::string& type, SliderSign sign, int axis, double y, const Quaternion* start = nullptr) {
  RobotParams robot;
  robot.type = type;
  robot.slider_sign = sign;
  if (type == "barrel") {
    robot.shell_mass = 1.0;
  }
  PhysicsParams physics;
  Rng rng(1);
  Robot r(robot, physics, rng);
  if (start) RobotProbe(r).setShellOrientation(*start);
  std::vector<double> motors(static_cast<size_t>(r.numMotors()), 0.0);
  motors[static_cast<size_t>(axis)] = y;
  r.setMotors(motors.data());
  Response out;
  std::vector<double> x(static_cast<size_t>(r.numSensors()));
  r.sensors(x.data());
  EXPECT_NEAR(x[static_cast<size_t>(axis)], 0.0, 1e-9) << "the axis must start horizontal";
  const int steps = static_cast<int>(std::lround(1.5 / r.dt()));
  for (int k = 0; k < steps; ++k) {
    r.step();
    r.sensors(x.data());
    out.highest = std::max(out.highest, x[static_cast<size_t>(axis)]);
    out.lowest = std::min(out.lowest, x[static_cast<size_t>(axis)]);
  }
  out.sensor_at_1_5s = x[static_cast<size_t>(axis)];
  out.slider = r.observe().sliders[static_cast<size_t>(axis)];
  return out;
}

// Body z of the Sphere horizontal: a quarter turn about world x.
const Quaternion kSphereZHorizontal = about(0, M_PI / 2);
// The Barrel lies with its axis along world -y (a quarter turn about x); rolled a quarter turn about its own axis,
// body y is horizontal.
const Quaternion kBarrelYHorizontal = multiply(about(0, M_PI / 2), about(2, M_PI / 2));

TEST(MotorSign, APositiveMotorRaisesItsAxisOnTheSphere) {
  for (int axis = 0; axis < 3; ++axis) {
    const Response r = hold("sphere", SliderSign::ShellMinusMass, axis, 0.5, axis == 2 ? &kSphereZHorizontal : nullptr);
    EXPECT_GT(r.highest, 0.3) << "axis " << axis;
    EXPECT_GT(r.sensor_at_1_5s, 0.3) << "axis " << axis;
    // The slider counts shell minus mass, as the original did: the servo holds it near +y * travel.
    EXPECT_GT(r.slider, 0.05) << "axis " << axis;
  }
}

TEST(MotorSign, APositiveMotorRaisesItsAxisOnTheBarrel) {
  for (int axis = 0; axis < 2; ++axis) {
    const Response r = hold("barrel", SliderSign::ShellMinusMass, axis, 0.5, axis == 1 ? &kBarrelYHorizontal : nullptr);
    EXPECT_GT(r.highest, 0.3) << "axis " << axis;
    EXPECT_GT(r.sensor_at_1_5s, 0.3) << "axis " << axis;
  }
}

TEST(MotorSign, TheMirroredSignMakesItFall) {
  for (int axis = 0; axis < 3; ++axis) {
    const Response r = hold("sphere", SliderSign::MassMinusShell, axis, 0.5, axis == 2 ? &kSphereZHorizontal : nullptr);
    EXPECT_LT(r.lowest, -0.3) << "sphere axis " << axis;
    EXPECT_LT(r.sensor_at_1_5s, -0.3) << "sphere axis " << axis;
    // The slider still counts shell minus mass: the mass sits on the positive side.
    EXPECT_LT(r.slider, -0.05) << "sphere axis " << axis;
  }
  for (int axis = 0; axis < 2; ++axis) {
    const Response r = hold("barrel", SliderSign::MassMinusShell, axis, 0.5, axis == 1 ? &kBarrelYHorizontal : nullptr);
    EXPECT_LT(r.lowest, -0.3) << "barrel axis " << axis;
    EXPECT_LT(r.sensor_at_1_5s, -0.3) << "barrel axis " << axis;
  }
}

// The key changes only the sign of the motor: -y on one robot is +y on the other, the same motion to the bit.
TEST(MotorSign, TheOtherSignIsTheSameRobotWithTheMotorNegated) {
  const Response original = hold("sphere", SliderSign::ShellMinusMass, 0, -0.7);
  const Response mirrored = hold("sphere", SliderSign::MassMinusShell, 0, 0.7);
  EXPECT_EQ(original.sensor_at_1_5s, mirrored.sensor_at_1_5s);
  EXPECT_EQ(original.slider, mirrored.slider);
  EXPECT_LT(original.slider, -0.05) << "y = -0.7 holds the mass on the positive side: shell minus mass < 0";
}

}  // namespace
}  // namespace gso::physics
