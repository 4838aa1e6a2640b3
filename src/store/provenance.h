// What made an output, written the same way into every record gso keeps: the program (name, version, git
// description, the physics engine's build) and the scene (its name and file, the seed, every parameter).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "scene/scene_params.h"
#include "store/records.h"

namespace gso::store {

// {"name": "gso", "version", "git", "physics_engine"}: meta.json's and summary.json's "program".
nlohmann::json programProvenance();

// {"scene": {"name", "file"}, "seed", "params"}, to merge into a record (json::update).
nlohmann::json sceneProvenance(const Scene& scene);

// A run's record with its provenance filled in (scene, seed, params, program, start); the status and what
// follows it are the caller's.
RunRecord runRecordOf(const Scene& scene, const std::string& started_utc);

}  // namespace gso::store
