// Everything a run needs, as one plain struct, and its mapping to and from scene files.
// The physics and controller parameter structs are plain data (no Simbody, no Eigen operations), so the
// scene module can describe them without depending on those libraries.
#pragma once

#include <string>
#include <vector>

#include "control/homeokinetic.h"
#include "physics/params.h"
#include "scene/param_table.h"

namespace gso {

struct ControllerParams {
  std::string type = "sine";            // constant | sine | homeokinetic
  std::vector<double> motors{0.0, 0.0, 0.0};      // constant: the motor values y
  std::vector<double> amplitude{0.8, 0.8, 0.8};   // sine: per motor
  std::vector<double> frequency{0.25, 0.15, 0.2}; // sine: [Hz] per motor
  std::vector<double> phase{0.0, 1.0, 2.0};       // sine: [rad] per motor
  // homeokinetic: the real-valued and boolean fields are bound directly; the few integer and enum
  // fields have scene-side mirrors (the table binds long long and strings) converted by toControl().
  control::HomeokineticParams homeokinetic;
  long long buffer_size = 50, steps = 1, root_e = 3, loga_e = 0;
  std::string model_s = "code_sd";        // none | paper_s | code_sd
  std::string reward_factor = "paper";    // paper | code_099 | code_095_linear (used when reward.type != none)
};

struct RewardSettings {
  std::string type = "none";  // none | speed | spin
  double scale = 3.0;
  double offset = 1.0;
  bool squash = false;
};

// Coloured uniform noise added to the sensors the controller sees (lpzrobots-facts §6).
struct NoiseParams {
  double strength = 0.05;  // s: U(-s, s) per step (sphere experiment 0.05)
  double tau = 0.25;       // colour: m <- m + sqrt(tau) U(-s, s) - tau m (sphere 0.25)
};

struct OutputParams {
  long long trace_every = 1;  // write every k-th control step to trace.csv
};

struct SceneParams {
  std::string name;           // from the file name unless set
  physics::RobotParams robot;
  physics::PhysicsParams physics;
  ControllerParams controller;
  RewardSettings reward;
  NoiseParams noise;
  double duration = 60.0;     // [s] simulated time
  long long seed = 0;
  OutputParams output;
};

// The controller and reward parameters as src/control expects them.
control::HomeokineticParams toControl(const SceneParams& p);
control::RewardParams toControlReward(const SceneParams& p);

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
