#include "run/scenes.h"

#include <filesystem>

#include "core/error.h"
#include "core/quote.h"
#include "physics/robot_definition.h"
#include "run/loop.h"

namespace gso::run {

std::unique_ptr<Scene> newScene() { return std::make_unique<Scene>(physics::robotTypes()); }

namespace {

// "FILE:LINE: " (or "--set: ") for the first of `keys` that was set, so that a check across keys names
// where the values came from; "" when all are defaults.
std::string originOf(const Scene& scene, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    const std::string o = scene.table.origin(k);
    if (!o.empty()) return o + ": ";
  }
  return "";
}

// The checks that need several keys together (the robot's geometry, the controller's lists against the
// robot's motors), made when the scene is opened: `gso params` refuses what `gso run` would.
void checkAcross(const Scene& scene) {
  const SceneParams& p = scene.params;
  physics::RobotDefinition robot;
  try {
    robot = physics::defineRobot(p.robot);
  } catch (const UserError& e) {
    throw UserError(originOf(scene, {"robot.range", "robot.stop_factor", "robot.type"}) + e.what());
  }
  try {
    makeController(p, robot.numSensors(), robot.numSliders(), Rng(0));
  } catch (const UserError& e) {
    throw UserError(originOf(scene, {"controller.amplitude", "controller.frequency", "controller.phase",
                                     "controller.motors", "robot.type"}) +
                    e.what());
  }
}

}  // namespace

std::unique_ptr<Scene> openScene(const std::string& file, const std::vector<std::string>& overrides) {
  auto scene = newScene();
  loadScene(*scene, file, overrides);
  checkAcross(*scene);
  return scene;
}

std::unique_ptr<Scene> openSceneWithFlags(const std::string& file, const std::vector<std::string>& overrides,
                                          const std::optional<std::string>& seed,
                                          const std::optional<std::string>& duration) {
  auto scene = openScene(file, overrides);
  if (seed) scene->table.applyValue("seed", seed->empty() ? "''" : *seed, "--seed");
  if (duration) scene->table.applyValue("duration", duration->empty() ? "''" : *duration, "--duration");
  return scene;
}

SceneSource::SceneSource(const std::string& file, std::vector<std::string> overrides)
    : file_(file),
      text_(std::make_shared<const std::string>(file.empty() ? "" : ParamTable::readYamlFile(file))),
      overrides_(std::move(overrides)) {
  open();
}

SceneSource SceneSource::with(const std::vector<std::string>& more) const {
  SceneSource s = *this;
  s.overrides_.insert(s.overrides_.end(), more.begin(), more.end());
  return s;
}

std::unique_ptr<Scene> SceneSource::open(const std::vector<std::string>& more) const {
  auto scene = newScene();
  std::vector<std::string> all = overrides_;
  all.insert(all.end(), more.begin(), more.end());
  loadSceneText(*scene, file_, *text_, all);
  checkAcross(*scene);
  return scene;
}

ShippedScenes::ShippedScenes(std::vector<std::string> places) : places_(std::move(places)) {
  for (const std::string& d : places_) {
    std::error_code ec;
    if (std::filesystem::is_directory(d, ec)) {
      dir_ = d;
      break;
    }
  }
}

std::string ShippedScenes::triedList() const {
  return places_.empty() ? "(the program's own path is unknown)" : quotePlaces(places_);
}

std::string ShippedScenes::resolve(const std::string& arg) const {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (arg.empty()) throw UserError("scene: the argument is empty (a scene file, or a shipped scene's name)");
  if (arg.find('/') != std::string::npos || fs::exists(arg, ec)) return arg;
  const std::string file = fs::path(arg).extension() == ".yaml" ? arg : arg + ".yaml";
  if (dir_.empty()) {
    throw UserError("scene '" + arg + "' is not a file, and no scenes directory was found (looked in " + triedList() +
                    ")");
  }
  const fs::path shipped = fs::path(dir_) / file;
  if (fs::is_regular_file(shipped, ec)) return shipped.string();
  throw UserError("scene '" + arg + "' not found: tried '" + (fs::current_path(ec) / arg).string() + "' and '" +
                  shipped.string() + "'");
}

}  // namespace gso::run
