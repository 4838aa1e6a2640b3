// The one way gso reads its JSON files (meta.json, error.json, summary.json, batch.json, sweep.json): with a
// size and nesting limit checked before parsing (a file nested 100 000 levels deep must not overflow the
// stack), and errors that name the file and, for fields, the field.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace gso::store {

// The JSON object in `file`. Throws UserError naming the file when it is missing, not a regular file, larger
// than 64 MiB, nested deeper than 64 levels, not valid JSON, or not an object.
nlohmann::json readJsonFile(const std::filesystem::path& file);

// As readJsonFile, but std::nullopt for a file that is absent or not a valid JSON object (the batch runner
// treats such a run file as damaged, and redoes the run). A directory in its place is still an error.
std::optional<nlohmann::json> readJsonFileIfValid(const std::filesystem::path& file);

// The value at a dotted path ("physics.dt") of j, or nullptr when there is none.
const nlohmann::json* findPath(const nlohmann::json& j, const std::string& dotted);

// The integer at `key` of `j`, in [lo, hi]; throws UserError naming the file and the field otherwise.
long long integerField(const nlohmann::json& j, const std::string& key, long long lo, long long hi,
                       const std::filesystem::path& file);

}  // namespace gso::store
