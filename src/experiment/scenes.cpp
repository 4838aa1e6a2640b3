#include "experiment/scenes.h"

#include "physics/robot_definition.h"

namespace gso::experiment {

std::unique_ptr<Scene> newScene() { return std::make_unique<Scene>(physics::robotTypes()); }

std::unique_ptr<Scene> openScene(const std::string& file, const std::vector<std::string>& overrides) {
  auto scene = newScene();
  loadScene(*scene, file, overrides);
  return scene;
}

}  // namespace gso::experiment
