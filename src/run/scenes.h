// Scenes as the experiment creates them: with the robots the physics module has registered, so that
// robot.type accepts exactly the robots that can be built.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene_params.h"

namespace gso::run {

// A scene holding the defaults.
std::unique_ptr<Scene> newScene();
// The defaults, then the scene file (if not empty), then each "key=value" override (loadScene).
std::unique_ptr<Scene> openScene(const std::string& file, const std::vector<std::string>& overrides);

// A scene as `gso run SCENE --set ... [--seed S] [--duration D]` opens it: the overrides, then the seed and the
// duration as the flags give them (an empty text is refused; the flags are named as the values' origin). gso.run
// and gso.Simulation open their scenes through it too.
std::unique_ptr<Scene> openSceneWithFlags(const std::string& file, const std::vector<std::string>& overrides,
                                          const std::optional<std::string>& seed,
                                          const std::optional<std::string>& duration);

// A scene file read once, with its overrides: every scene a campaign opens from it sees the same text, however
// long the campaign runs and whatever happens to the file meanwhile, and the file is read once rather than at
// every stage. Copies share the text.
class SceneSource {
 public:
  SceneSource() = default;
  // Reads the file (none when empty) and opens the scene once, so a bad file or override is refused here.
  SceneSource(const std::string& file, std::vector<std::string> overrides);
  // A source with more overrides, applied after these.
  SceneSource with(const std::vector<std::string>& more) const;
  // The scene, with `more` overrides after the source's.
  std::unique_ptr<Scene> open(const std::vector<std::string>& more = {}) const;
  const std::string& file() const { return file_; }
  const std::vector<std::string>& overrides() const { return overrides_; }

 private:
  std::string file_;
  std::shared_ptr<const std::string> text_ = std::make_shared<const std::string>();
  std::vector<std::string> overrides_;
};

// The shipped scenes (scenes/*.yaml, installed as PREFIX/share/gso/scenes), which a bare name such as "fig3_speed"
// names: found by the command line relative to its executable and by the Python module relative to its own file,
// so that both take the same names.
class ShippedScenes {
 public:
  // The first of `places` that is a directory holds the scenes; none when none is.
  explicit ShippedScenes(std::vector<std::string> places);
  const std::string& dir() const { return dir_; }  // empty when no place is a directory
  // The places looked in, quoted and separated by commas, for messages.
  std::string triedList() const;
  // A scene argument as a file to open: an existing file, or any path with a directory part, as given (a missing
  // one is named when it is opened); otherwise a bare name ("fig3_speed", "fig3_speed.yaml") of a shipped scene.
  // Throws UserError naming the argument and what was tried.
  std::string resolve(const std::string& arg) const;

 private:
  std::vector<std::string> places_;
  std::string dir_;
};

}  // namespace gso::run
