// The Barrel (paper Sec. 4, Fig. 2): a cylinder of length = diameter with two masses on sliders along the body
// x and y axes, lying with its axis (body z) horizontal, sensing the world z-component of body x and y
// (docs/model.md §1).
#include <Simbody.h>

#include "physics/robots/robots.h"

namespace gso::physics {

namespace {

Rotation3 toArray(const SimTK::Rotation& R) {
  return {R[0][0], R[0][1], R[0][2], R[1][0], R[1][1], R[1][2], R[2][0], R[2][1], R[2][2]};
}

// The cylinder axis (body z) along world -y, as in the original.
const SimTK::Rotation kLying(SimTK::Pi / 2, SimTK::XAxis);

}  // namespace

RobotDefinition defineBarrel(const RobotParams& p) {
  RobotDefinition d = baseDefinition(p);
  d.shape = ShellShape::Cylinder;
  const double r = d.radius;
  d.half_length = p.diameter / 2;
  SimTK::UnitInertia unit;
  if (p.shell_inertia == ShellInertia::Thin) {
    const double perp = r * r / 2 + (2 * d.half_length) * (2 * d.half_length) / 12;
    unit = SimTK::UnitInertia(perp, perp, r * r);
  } else {
    unit = SimTK::UnitInertia::cylinderAlongZ(r, d.half_length);
  }
  d.shell_unit_inertia = {unit.getMoments()[0], unit.getMoments()[1], unit.getMoments()[2]};
  d.slider_axes = {0, 1};
  d.sensor_axes = {0, 1};
  d.rest_orientation = toArray(kLying);
  // Lying on the ground, with random heading and random roll about its own axis.
  d.random_orientation = [](Rng& rng) {
    const double yaw = rng.uniform(-SimTK::Pi, SimTK::Pi), roll = rng.uniform(-SimTK::Pi, SimTK::Pi);
    return toArray(SimTK::Rotation(yaw, SimTK::ZAxis) * kLying * SimTK::Rotation(roll, SimTK::ZAxis));
  };
  d.shell_rgba = {0.96f, 0.82f, 0.55f, 0.22f};
  return d;
}

}  // namespace gso::physics
