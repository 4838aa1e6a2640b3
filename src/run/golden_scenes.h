// The golden scenes of the renderer's regression tests: the Sphere and the Barrel as the physics module
// describes them (physics::describe, the same description the videos draw), at fixed poses; and the explicit
// regeneration of tests/golden/ (`gso golden --update`).
#pragma once

#include <string>

#include "core/scene_description.h"
#include "run/video.h"

namespace gso::run {

SceneDescription goldenSphereScene();  // tilted Sphere of the default parameters, masses displaced
SceneDescription goldenBarrelScene();  // Barrel lying on the ground, rolled by 30 degrees

// Renders the goldens with `video`'s GL renderer and overlay (asked for once golden_dir is known to be writable) and
// writes sphere.png, barrel.png, overlay.png and MESA_VERSION.txt into golden_dir. Returns the number of images
// written. Throws UserError without OSMesa.
int updateGoldenImages(const std::string& golden_dir, const VideoSource& video);

}  // namespace gso::run
