// Scenes as the experiment creates them: with the robots the physics module has registered, so that
// robot.type accepts exactly the robots that can be built.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scene/scene_params.h"

namespace gso::run {

// A scene holding the defaults.
std::unique_ptr<Scene> newScene();
// The defaults, then the scene file (if not empty), then each "key=value" override (loadScene).
std::unique_ptr<Scene> openScene(const std::string& file, const std::vector<std::string>& overrides);

}  // namespace gso::run
