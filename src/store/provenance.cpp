#include "store/provenance.h"

namespace gso::store {

nlohmann::json programProvenance() { return Program::current().toJson(); }

nlohmann::json sceneProvenance(const Scene& scene) { return runRecordOf(scene, "").sceneJson(); }

RunRecord runRecordOf(const Scene& scene, const std::string& started_utc) {
  RunRecord r;
  r.scene_name = scene.params.name;
  r.scene_file = scene.file;
  r.seed = scene.params.seed;
  r.params = scene.table.toJson();
  r.program = Program::current();
  r.started_utc = started_utc;
  return r;
}

}  // namespace gso::store
