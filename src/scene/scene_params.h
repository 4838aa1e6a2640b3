// Everything a run needs, as one plain struct of the modules' own parameter structs, and its mapping to and
// from scene files. The structs hold the defaults; registerSceneParams binds every field to its scene key with
// unit, range and description, and parses each choice into its enum once.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "control/params.h"
#include "physics/params.h"
#include "render/render_params.h"
#include "scene/param_table.h"

namespace gso {

struct OutputParams {
  long long trace_every = 1;  // write every k-th control step to trace.csv
  double trace_from = 0.0;    // [s] simulated time of the first row written (the summary still uses every step)
  // [s] of simulated time between the run's checkpoints (DIR/checkpoint.bin), from which a batch resumes a run that
  // was killed; 0: none.
  double checkpoint_every = 0.0;
};

// A named set of physics.contact.* values that a scene names instead of writing them out; a key the scene (or
// --set) gives explicitly wins over the preset (loadScene; docs/model.md §3).
enum class ContactPreset {
  None,              // the keys as they stand
  OdeFoam2007April,  // the April-2007 program's foam-on-plastic ODE contact in SI units (contactPresetValues)
  Foam2007April,     // the same contact as the continuous-time law it is at the program's dt of 0.01 s
};

struct SceneParams {
  std::string name;  // from the file name unless set
  ContactPreset contact_preset = ContactPreset::None;
  physics::RobotParams robot;
  physics::PhysicsParams physics;
  control::ControllerParams controller;
  control::RewardParams reward;
  control::NoiseParams noise;
  double duration = 60.0;  // [s] simulated time
  long long seed = 0;
  OutputParams output;
  render::VideoParams video;
};

// The robot types a scene may name (robot.type), as registered by the physics module.
using RobotTypes = std::vector<std::string>;

// Binds every field of `p` to its scene key. `p` must hold its defaults (a fresh SceneParams): the values it
// holds are registered as the defaults.
void registerSceneParams(ParamTable& table, SceneParams& p, const RobotTypes& robot_types);

// A loaded scene: the values and the table that knows where each came from. The table holds pointers into
// `params`, so a Scene is neither copied nor moved: it is created in place (std::make_unique<Scene>(...)).
class Scene {
 public:
  explicit Scene(const RobotTypes& robot_types);
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  Scene(Scene&&) = delete;
  Scene& operator=(Scene&&) = delete;

  SceneParams params;
  ParamTable table;
  std::string file;
};

// The keys and values a contact preset stands for, in the order they are applied.
std::vector<std::pair<std::string, std::string>> contactPresetValues(ContactPreset preset);

// Loads the scene file (if not empty) over the defaults, then each "key=value" override in order.
// Throws ParamError with file, line, key and value named.
void loadScene(Scene& scene, const std::string& file, const std::vector<std::string>& overrides);
// The same from the file's text, read earlier (ParamTable::readYamlFile); `file` names it in messages.
void loadSceneText(Scene& scene, const std::string& file, const std::string& text,
                   const std::vector<std::string>& overrides);

}  // namespace gso
