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

// How a run is filmed (gso run --video, gso render). Mirrors render::RenderParams with scene-file types.
struct VideoSettings {
  long long width = 1280, height = 720;  // [px]
  double fps = 30.0;                     // video frames per second
  double playback_speed = 1.0;           // simulated seconds per video second
  double start = 0.0;                    // [s] simulated time of the first frame
  double end = 0.0;                      // [s] of the last frame; 0 = the end of the run
  std::string codec = "avc1";            // avc1 (H.264) | mp4v
  bool shadows = true;
  long long msaa = 4;                    // 0, 2, 4, 8
  bool trail = true;
  double trail_seconds = 20.0;           // [s] of path drawn behind the robot
  bool overlay = true;
  double window = 30.0;                  // [s] time window of the strip charts
  std::string camera = "chase";          // chase | fixed | top
  double camera_distance = 4.0;          // [m]
  double camera_elevation = 25.0;        // [deg]
  double camera_azimuth = -60.0;         // [deg]
  double camera_fov = 45.0;              // [deg]
  std::vector<double> camera_eye{4.0, -4.0, 2.5};    // [m] fixed camera
  std::vector<double> camera_target{0.0, 0.0, 0.5};  // [m] fixed camera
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
  VideoSettings video;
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
