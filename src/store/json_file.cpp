#include "store/json_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"

namespace gso::store {

namespace {

using nlohmann::json;

constexpr long long kMaxBytes = 64LL << 20;
constexpr int kMaxDepth = 64;

// Reads the file's text, or explains why not; `absent` is set when there is no file at all.
std::string readText(const std::filesystem::path& file, bool& absent) {
  absent = false;
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    absent = errno == ENOENT;
    throw UserError(fmt::format("cannot read '{}': {}", file.string(), std::strerror(errno)));
  }
  if (S_ISDIR(st.st_mode)) throw UserError(fmt::format("'{}' is a directory, not a JSON file", file.string()));
  if (!S_ISREG(st.st_mode)) throw UserError(fmt::format("'{}' is not a regular file", file.string()));
  if (st.st_size > kMaxBytes) {
    throw UserError(fmt::format("'{}' is {} bytes; gso's JSON files are at most {}", file.string(),
                                static_cast<long long>(st.st_size), kMaxBytes));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UserError(fmt::format("cannot read '{}': {}", file.string(), std::strerror(errno)));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The deepest nesting of arrays and objects, outside strings.
int depthOf(const std::string& text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > kMaxDepth) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

json parse(const std::filesystem::path& file, const std::string& text) {
  if (depthOf(text) > kMaxDepth) {
    throw UserError(fmt::format("'{}' is nested deeper than {} levels: not a gso file", file.string(), kMaxDepth));
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const size_t colon = what.find(": ");  // drop nlohmann's "[json.exception.parse_error.101] parse error"
    throw UserError(fmt::format("'{}' is not valid JSON ({})", file.string(),
                                colon == std::string::npos ? what : what.substr(colon + 2)));
  } catch (const json::out_of_range& e) {  // a number beyond a double, e.g. 2.1e308
    std::string what = e.what();
    const size_t bracket = what.find("] ");  // drop nlohmann's "[json.exception.out_of_range.406]"
    throw UserError(fmt::format("'{}' holds a number a double cannot hold ({})", file.string(),
                                bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
  if (!j.is_object()) throw UserError(fmt::format("'{}' holds JSON, but not an object", file.string()));
  return j;
}

}  // namespace

json readJsonFile(const std::filesystem::path& file) {
  bool absent = false;
  return parse(file, readText(file, absent));
}

std::optional<json> readJsonFileIfValid(const std::filesystem::path& file) {
  bool absent = false;
  std::string text;
  try {
    text = readText(file, absent);
  } catch (const UserError&) {
    if (absent) return std::nullopt;
    throw;
  }
  try {
    return parse(file, text);
  } catch (const UserError&) {
    return std::nullopt;
  }
}

const json* findPath(const json& j, const std::string& dotted) {
  const json* node = &j;
  size_t start = 0;
  for (;;) {
    const size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

long long integerField(const json& j, const std::string& key, long long lo, long long hi,
                       const std::filesystem::path& file) {
  const json v = j.is_object() ? j.value(key, json()) : json();
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) {
    throw UserError(fmt::format("'{}': field '{}' = {} is not an integer from {} to {}", file.string(), key,
                                v.is_null() ? "(missing)" : v.dump(), lo, hi));
  }
  return v.get<long long>();
}

}  // namespace gso::store
