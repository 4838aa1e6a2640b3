// Everything a run needs, as one plain struct, and its mapping to and from scene files.
// The physics and controller parameter structs are plain data (no Simbody, no Eigen operations), so the
// scene module can describe them without depending on those libraries.
#pragma once

#include <string>
#include <vector>

#include "physics/params.h"
#include "scene/param_table.h"

namespace gso {

struct ControllerParams {
  std::string type = "sine";            // constant | sine
  std::vector<double> motors{0.0, 0.0, 0.0};      // constant: the motor values y
  std::vector<double> amplitude{0.8, 0.8, 0.8};   // sine: per motor
  std::vector<double> frequency{0.25, 0.15, 0.2}; // sine: [Hz] per motor
  std::vector<double> phase{0.0, 1.0, 2.0};       // sine: [rad] per motor
};

struct OutputParams {
  long long trace_every = 1;  // write every k-th control step to trace.csv
};

struct SceneParams {
  std::string name;           // from the file name unless set
  physics::RobotParams robot;
  physics::PhysicsParams physics;
  ControllerParams controller;
  double duration = 60.0;     // [s] simulated time
  long long seed = 0;
  OutputParams output;
};

// Binds every field of `p` to its scene key, with default, unit, range and description.
void registerSceneParams(ParamTable& table, SceneParams& p);

// A loaded scene: the values and the table that knows where each came from.
struct Scene {
  SceneParams params;
  ParamTable table;
  std::string file;
};

// Loads defaults, then the scene file (if not empty), then each "key=value" override in order.
// Throws ParamError with file, line, key and value named.
void loadScene(Scene& scene, const std::string& file, const std::vector<std::string>& overrides);

}  // namespace gso
