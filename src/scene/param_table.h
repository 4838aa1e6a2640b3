// ParamTable: the single registry of every tunable of a run. Each parameter binds a dotted key (as written in
// the scene file) to a field of a plain struct, together with its default, unit, valid range and a one-line
// description. Scene files (YAML) and `--set key=value` overrides are mapped onto the registered fields with
// strict validation; anything unknown, mistyped or out of range is refused with a message naming the source,
// line, key and offending value, because researchers see these messages verbatim.
//
// Loading is transactional: a document or override is fully validated before any target is written, so after
// a ParamError the targets still hold the values they had before the failed call.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/error.h"

namespace gso {

class ParamError : public UserError {
 public:
  using UserError::UserError;
};

class ParamTable {
 public:
  static constexpr size_t kUnboundedLength = std::numeric_limits<size_t>::max();

  ParamTable() = default;
  // Targets are raw pointers into the caller's struct; a copy would silently write to the same fields.
  ParamTable(const ParamTable&) = delete;
  ParamTable& operator=(const ParamTable&) = delete;
  ParamTable(ParamTable&&) = default;
  ParamTable& operator=(ParamTable&&) = default;

  // Registration. `path` is the dotted key as written in the scene file ("robot.type", "physics.dt").
  // The value *target holds when it is registered is the parameter's default: the struct's initialiser is
  // the one place a default is written, and registration never writes to a target. Registration mistakes
  // (duplicate path, a path that is also a section of another path, default outside its range, null target)
  // throw std::logic_error. Range bounds may be +-infinity for "unbounded"; values must always be finite.
  void addReal(const std::string& path, double* target, double lo, double hi, const std::string& unit,
               const std::string& description);
  void addInt(const std::string& path, long long* target, long long lo, long long hi, const std::string& unit,
              const std::string& description);
  void addInt(const std::string& path, int* target, int lo, int hi, const std::string& unit,
              const std::string& description);
  void addBool(const std::string& path, bool* target, const std::string& description);
  // A choice parsed once into an enum: `choices` maps each name to its value.
  template <typename E>
  void addChoice(const std::string& path, E* target, const std::vector<std::pair<std::string, E>>& choices,
                 const std::string& description);
  // A choice among names known only at run time (e.g. the registered robots); the target keeps the name.
  void addChoice(const std::string& path, std::string* target, const std::vector<std::string>& choices,
                 const std::string& description);
  void addString(const std::string& path, std::string* target, const std::string& description);
  // A list of reals, each within [lo, hi], with a length in [min_len, max_len] (kUnboundedLength: no limit).
  void addRealList(const std::string& path, std::vector<double>* target, double lo, double hi, size_t min_len,
                   size_t max_len, const std::string& unit, const std::string& description);
  // A fixed list of three reals (a point or a vector).
  void addRealList(const std::string& path, std::array<double, 3>* target, double lo, double hi,
                   const std::string& unit, const std::string& description);
  // A duration in seconds. Accepts a plain number (seconds) or a string with a unit: "90s", "1.5m", "60min",
  // "2h", "500ms". Range checked in seconds.
  void addDuration(const std::string& path, double* target, double lo, double hi, const std::string& description);

  // Apply a YAML document. Every scalar leaf's full dotted path must be a registered key; nested maps give
  // the dots ("physics: {dt: 0.01}" is physics.dt; a dotted key "physics.dt: 0.01" is accepted too). Lists
  // are only accepted for list params. An empty document changes nothing.
  void loadYamlFile(const std::string& file);  // file must exist: else ParamError naming it
  // The text loadYamlFile would load: a regular file of at most 1 MiB without NUL bytes; else ParamError.
  static std::string readYamlFile(const std::string& file);
  void loadYamlString(const std::string& text, const std::string& source_name);
  // "physics.dt=0.005"; the value text is parsed as YAML ("[0.1, 0.2]" for lists, "true", "sphere").
  // Source name in messages is "--set".
  void applyOverride(const std::string& assignment);
  // Parse just a value for a key, as if from --set (used for dedicated flags like --seed, --duration).
  // String params fall back to the verbatim text when it is not a single YAML scalar ("a: b", "#1"), since
  // shell users should not need YAML quoting for free text. A section key takes a map: "physics={dt: 0.01}".
  void applyValue(const std::string& path, const std::string& value_text, const std::string& source_name);
  // The text of a typed value (a JSON boolean, number or string, or an array of them: what a caller holding typed
  // values, the Python module, gives) that applyValue reads back for `path` as exactly that value, so that typed
  // values go through --set's one validation: a string as it is when YAML reads it back as that one scalar ("2s",
  // "a,b", "x y"), else JSON-quoted (JSON is YAML flow: '"a: b"', '"#1"', '"[x"' are strings); numbers as nlohmann
  // writes them, which read back as the same double; an array as JSON, every string in it quoted. A list for a
  // string key is refused here (ParamError naming source_name), by the scene reader's check, because applyValue
  // would take its text as the string. Throws std::invalid_argument for null, an object or a non-finite number,
  // which the caller refuses first in its own terms.
  std::string valueText(const std::string& path, const nlohmann::json& value, const std::string& source_name) const;

  bool has(const std::string& path) const;
  // Where the value in force came from: "FILE:LINE" for a scene file, "--set" (or the flag), "" for the default.
  std::string origin(const std::string& path) const;
  // Registered keys in registration order.
  std::vector<std::string> keys() const;
  // True if the value in force equals the registered default. Throws std::logic_error for an unknown path.
  bool isDefault(const std::string& path) const;

  // All values in force, nested as in the scene file: {"robot": {"type": "sphere", ...}, ...}.
  // Durations are given in seconds. Loading toJson().dump() into a fresh table reproduces every value.
  nlohmann::json toJson() const;
  // Same but each leaf is {"type", "value", "default", "unit", "range", "description"}; "range" is [lo, hi]
  // for numbers (null for an infinite bound), the list of choices for a choice, null otherwise; lists add
  // "length": [min, max] (max null when unbounded).
  nlohmann::json describeJson() const;
  // Human-readable listing for `gso params SCENE`: a header, then one line per key in registration order
  // with aligned columns key, value in force, unit, range/choices, default, description. Lines whose value
  // differs from the default start with '*'.
  std::string describe() const;
  // Re-writes all defaults into targets.
  void resetToDefaults();
  // Every registered key with its default, nested as in the scene file (what toJson() gives before loading).
  nlohmann::json defaultsJson() const;

 private:
  enum class Kind { Real, Int, Bool, Choice, String, RealList, Duration };
  // Alternatives in the same order in both variants, so a value's index matches its target's index.
  using Value = std::variant<double, long long, bool, std::string, std::vector<double>>;
  // An enum choice, reached through its names.
  struct ChoiceTarget {
    std::function<std::string()> get;
    std::function<void(const std::string&)> set;
  };
  using Target = std::variant<double*, long long*, int*, bool*, std::string*, std::vector<double>*,
                              std::array<double, 3>*, ChoiceTarget>;

  struct Param {
    std::string path;
    Kind kind = Kind::Real;
    Target target;
    Value def;
    double lo = 0, hi = 0;            // Real, RealList (per entry), Duration (seconds)
    long long ilo = 0, ihi = 0;       // Int
    size_t min_len = 0, max_len = 0;  // RealList
    std::vector<std::string> choices;
    std::string unit;
    std::string description;
  };
  class Loader;  // walks YAML nodes; defined in the .cpp so the header does not depend on yaml-cpp

  void add(Param p);
  void addIntParam(const std::string& path, Target target, long long def, long long lo, long long hi,
                   const std::string& unit, const std::string& description);
  void addEnumChoice(const std::string& path, ChoiceTarget target, std::vector<std::string> names,
                     const std::string& description);
  Value current(const Param& p) const;
  void store(const Param& p, const Value& v) const;

  std::vector<Param> params_;
  mutable std::vector<std::string> origins_;  // by param index, set when a value is committed
  std::map<std::string, size_t> index_;       // path -> position in params_
  std::set<std::string> sections_;            // every proper prefix of a registered path ("physics")
};

template <typename E>
void ParamTable::addChoice(const std::string& path, E* target, const std::vector<std::pair<std::string, E>>& choices,
                           const std::string& description) {
  if (target == nullptr) throw std::logic_error("ParamTable: key '" + path + "': null target");
  std::vector<std::string> names;
  for (const auto& c : choices) names.push_back(c.first);
  ChoiceTarget t;
  t.get = [target, choices, path]() -> std::string {
    for (const auto& c : choices) {
      if (c.second == *target) return c.first;
    }
    throw std::logic_error("ParamTable: key '" + path + "' holds a value without a name");
  };
  t.set = [target, choices](const std::string& name) {
    for (const auto& c : choices) {
      if (c.first == name) *target = c.second;
    }
  };
  addEnumChoice(path, std::move(t), std::move(names), description);
}

}  // namespace gso
