// Pieces of the sensorimotor loop shared by `gso run` and `gso replay`, so that both build the same
// controller from the same scene and seed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "control/controller.h"
#include "core/rng.h"
#include "scene/scene_params.h"

namespace gso::experiment {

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

// The controller's columns of a trace, written by one piece of code for `gso run` and `gso replay` so that
// their columns agree: ",xn0..,y0..,reward,<internal names>" and, per row, the matching values. When the
// controller has internals, they are read from it into `internals` first.
void appendControllerHeader(fmt::memory_buffer& out, int sensors, int motors,
                            const std::vector<std::string>& internal_names);
void appendControllerRow(fmt::memory_buffer& out, const std::vector<double>& xn, const std::vector<double>& y,
                         double reward, const control::Controller& controller, std::vector<double>& internals);

}  // namespace gso::experiment
