// Pieces of the sensorimotor loop shared by `gso run` and `gso replay`, so that both build the same
// controller from the same scene and seed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/rng.h"
#include "scene/scene_params.h"

namespace gso::run {

// The run's random streams, split from the one seeded generator in a fixed order. The controller's
// stream therefore does not depend on whether the robot drew random initial conditions, which lets a
// replay without physics reproduce the controller of a run.
struct Streams {
  explicit Streams(long long seed);
  Rng robot;
  Rng controller;
  Rng noise;
};

// Throws UserError when a per-motor list does not match the robot.
std::unique_ptr<control::Controller> makeController(const SceneParams& p, int sensors, int motors, Rng rng);

}  // namespace gso::run
