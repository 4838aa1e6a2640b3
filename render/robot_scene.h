// The Sphere and the Barrel as drawable primitives, from their pose and slider positions alone. Both
// `gso run --video` / `gso render` (from the recorded trace) and the golden images use this one builder,
// so the golden tests cover what the videos show.
#pragma once

#include "core/scene_description.h"

namespace gso::render {

struct RobotGeometry {
  bool barrel = false;       // false: spherical shell; true: cylinder with its axis along body z
  int sliders = 3;           // masses on body x, y (and z)
  double radius = 0.5;       // [m] shell radius
  double half_length = 0.5;  // [m] barrel only
  double mass_radius = 0.065;  // [m] drawn radius of each internal mass
  double rail_half = 0.48;   // [m] half length of each drawn slider rail
};

// `sliders` holds geometry.sliders positions [m] along the body axes; `time` is the simulated time [s].
SceneDescription robotScene(const RobotGeometry& geometry, const Pose& body, const double* sliders, double time);

}  // namespace gso::render
