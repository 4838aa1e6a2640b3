#include "store/provenance.h"

namespace gso::store {

nlohmann::json programProvenance() { return Program::current().toJson(); }

nlohmann::json sceneProvenance(const Scene& scene) {
  const RunRecord r = runRecordOf(scene, "");
  return {{"scene", {{"name", r.scene_name}, {"file", r.scene_file}}}, {"seed", r.seed}, {"params", r.params}};
}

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
