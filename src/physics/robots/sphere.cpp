// The Sphere (paper Sec. 4, Fig. 1): a spherical shell with three masses on orthogonal sliders through its
// centre along the body axes, sensing the world z-component of each body axis (docs/model.md §1).
#include <Simbody.h>

#include <cmath>

#include "physics/robots/robots.h"

namespace gso::physics {

namespace {

Rotation3 toArray(const SimTK::Rotation& R) {
  return {R[0][0], R[0][1], R[0][2], R[1][0], R[1][1], R[1][2], R[2][0], R[2][1], R[2][2]};
}

}  // namespace

RobotDefinition defineSphere(const RobotParams& p) {
  RobotDefinition d = baseDefinition(p);
  d.shape = ShellShape::Sphere;
  const double r = d.radius;
  const SimTK::UnitInertia unit =
      p.shell_inertia == ShellInertia::Thin ? SimTK::UnitInertia(2.0 / 3.0 * r * r) : SimTK::UnitInertia::sphere(r);
  d.shell_unit_inertia = {unit.getMoments()[0], unit.getMoments()[1], unit.getMoments()[2]};
  d.slider_axes = {0, 1, 2};
  d.sensor_axes = {0, 1, 2};
  // Uniformly random in SO(3): Shoemake's unit quaternion from three uniforms.
  d.random_orientation = [](Rng& rng) {
    const double u1 = rng.uniform01(), u2 = rng.uniform01(), u3 = rng.uniform01();
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    const SimTK::Quaternion q(a * std::sin(2 * SimTK::Pi * u2), a * std::cos(2 * SimTK::Pi * u2),
                              b * std::sin(2 * SimTK::Pi * u3), b * std::cos(2 * SimTK::Pi * u3));
    return toArray(SimTK::Rotation(q));
  };
  d.shell_rgba = {0.62f, 0.80f, 0.96f, 0.20f};
  return d;
}

}  // namespace gso::physics
