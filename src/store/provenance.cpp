#include "store/provenance.h"

#include "core/version.h"

namespace gso::store {

nlohmann::json programProvenance() {
  return {{"name", "gso"}, {"version", kVersion}, {"git", kGitDescribe}, {"physics_engine", kSimbodyBuild}};
}

nlohmann::json sceneProvenance(const Scene& scene) {
  return {{"scene", {{"name", scene.params.name}, {"file", scene.file}}},
          {"seed", scene.params.seed},
          {"params", scene.table.toJson()}};
}

}  // namespace gso::store
