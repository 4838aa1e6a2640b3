// The field reader of the records' fromJson (records.cpp, paper_record.cpp): every error names the file, what
// the object is ("the summary", "a failure") and the field. Internal to the store.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace gso::store {

// Reads the fields of one JSON object of a file; every error names the file, what the object is and the field.
class Fields {
 public:
  // Holds `j` by reference: it must outlive the reader (a temporary JSON is refused at compile time).
  Fields(const nlohmann::json& j, std::filesystem::path file, std::string where)
      : j_(j), file_(std::move(file)), where_(std::move(where)) {
    if (!j_.is_object()) fail("is not an object", "");
  }
  Fields(nlohmann::json&&, std::filesystem::path, std::string) = delete;
  bool has(const char* key) const { return j_.contains(key) && !j_[key].is_null(); }
  const nlohmann::json& at(const char* key) const {
    static const nlohmann::json null;
    return j_.contains(key) ? j_[key] : null;
  }
  // A number, or NaN for null: JSON has no NaN, and nlohmann::json writes one as null.
  double numberOrNaN(const char* key) const {
    if (at(key).is_null() && j_.contains(key)) return std::nan("");
    return number(key);
  }
  bool boolean(const char* key) const {
    if (!at(key).is_boolean()) fail("has no true or false", key);
    return at(key).get<bool>();
  }
  double number(const char* key) const {
    if (!at(key).is_number()) fail("has no number", key);
    return at(key).get<double>();
  }
  std::optional<double> optionalNumber(const char* key) const {
    if (!has(key)) return std::nullopt;
    return number(key);
  }
  long long integer(const char* key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<std::uint64_t>() > kMaxInteger)) {
      fail("has no integer", key);
    }
    return v.get<long long>();
  }
  // An integer in [lo, hi]: a record's count or seed, named as the record's field (not as the flag it came from).
  long long integerIn(const char* key, long long lo, long long hi) const {
    const long long v = integer(key);
    if (v < lo || v > hi) {
      throw UserError(
          fmt::format("{}: {} has '{}' = {}, not an integer from {} to {}", file_.string(), where_, key, v, lo, hi));
    }
    return v;
  }
  std::uint64_t unsignedInteger(const char* key) const {
    if (!at(key).is_number_unsigned()) fail("has no non-negative integer", key);
    return at(key).get<std::uint64_t>();
  }
  std::string string(const char* key) const {
    if (!at(key).is_string()) fail("has no string", key);
    return at(key).get<std::string>();
  }
  std::vector<std::string> strings(const char* key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_array()) fail("has no list of strings", key);
    std::vector<std::string> out;
    for (const nlohmann::json& e : v) {
      if (!e.is_string()) fail("has no list of strings", key);
      out.push_back(e.get<std::string>());
    }
    return out;
  }
  std::map<std::string, std::string> stringMap(const char* key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_object()) fail("has no object of strings", key);
    std::map<std::string, std::string> out;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!it->is_string()) fail("has no object of strings", key);
      out[it.key()] = it->get<std::string>();
    }
    return out;
  }
  const nlohmann::json& object(const char* key) const {
    if (!at(key).is_object()) fail("has no object", key);
    return at(key);
  }
  const nlohmann::json& array(const char* key) const {
    if (!at(key).is_array()) fail("has no list", key);
    return at(key);
  }
  void format(const char* expected) const {
    if (!at("format").is_string() || at("format").get<std::string>() != expected) {
      throw UserError(fmt::format("{}: {} has format {}, expected \"{}\"", file_.string(), where_,
                                  at("format").is_null() ? "(none)" : at("format").dump(), expected));
    }
  }
  [[noreturn]] void fail(const char* what, const char* key) const {
    if (*key == '\0') throw UserError(fmt::format("{}: {} {}", file_.string(), where_, what));
    throw UserError(fmt::format("{}: {} {} '{}'", file_.string(), where_, what, key));
  }

 private:
  static constexpr std::uint64_t kMaxInteger = static_cast<std::uint64_t>(std::numeric_limits<long long>::max());
  const nlohmann::json& j_;
  std::filesystem::path file_;
  std::string where_;
};

}  // namespace gso::store
