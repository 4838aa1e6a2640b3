// File helpers shared by the tests that run whole programs and batches.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace gso::testing_support {

// A fresh, empty directory under the build tree's test-tmp/ (the test temp dir where no build tree is known):
// two checkouts whose suites run at once never share a directory. '/' in the name (parameterised tests)
// becomes '_'.
inline std::filesystem::path freshDir(const std::string& prefix, std::string name) {
  std::replace(name.begin(), name.end(), '/', '_');
#ifdef GSO_BINARY_DIR
  const std::filesystem::path root = std::filesystem::path(GSO_BINARY_DIR) / "test-tmp";
#else
  const std::filesystem::path root = ::testing::TempDir();
#endif
  const std::filesystem::path d = root / (prefix + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The 64-bit FNV-1a hash of text as 16 lower-case hex digits: what meta.json records of a trace, computed here on
// its own so that a test checks gso's digest against an independent one.
inline std::string fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A CSV file as rows of cells, split at every comma (no quoting: gso writes none); a row ending in a comma
// ends in an empty cell.
inline std::vector<std::vector<std::string>> readCsvCells(const std::filesystem::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(readFile(p));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

inline std::string writeScene(const std::filesystem::path& dir, const std::string& text) {
  const std::filesystem::path p = dir / "scene.yaml";
  std::ofstream(p) << text;
  return p.string();
}

// Runs a shell command; returns its exit status (-1 if it did not exit) and what it printed on stdout
// (and on stderr too when the command redirects it, e.g. "... 2>&1").
struct CommandResult {
  int status;
  std::string output;
};
inline CommandResult runCommand(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

// The message of the exception of type E that `f` throws, or "(no error)".
template <typename E>
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

// The types of an MP4 file's top-level boxes in file order ("ftyp", "moov", "mdat", ...), read from their
// 8-byte headers (a size of 1 means a 64-bit size follows). A file whose index is at the front
// ("faststart", playable while it downloads) has "moov" before "mdat".
inline std::vector<std::string> mp4TopLevelBoxes(const std::filesystem::path& file) {
  std::vector<std::string> boxes;
  std::ifstream f(file, std::ios::binary);
  const auto size = std::filesystem::file_size(file);
  uint64_t offset = 0;
  while (offset + 8 <= size && boxes.size() < 64) {
    f.seekg(static_cast<std::streamoff>(offset));
    unsigned char h[16] = {0};
    f.read(reinterpret_cast<char*>(h), 8);
    uint64_t box = (uint64_t{h[0]} << 24) | (uint64_t{h[1]} << 16) | (uint64_t{h[2]} << 8) | h[3];
    boxes.emplace_back(reinterpret_cast<char*>(h) + 4, 4);
    if (box == 1) {
      f.read(reinterpret_cast<char*>(h + 8), 8);
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    }
    if (box < 8) break;
    offset += box;
  }
  return boxes;
}

// Success when the file has both an index ("moov") and media data ("mdat") at the top level, the index first
// (faststart); otherwise a failure listing the boxes found.
inline ::testing::AssertionResult mp4IndexBeforeData(const std::filesystem::path& file) {
  const std::vector<std::string> boxes = mp4TopLevelBoxes(file);
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  if (moov != boxes.end() && mdat != boxes.end() && moov < mdat) return ::testing::AssertionSuccess();
  std::string list;
  for (const auto& b : boxes) list += (list.empty() ? "" : " ") + b;
  return ::testing::AssertionFailure() << file << ": top-level boxes " << list << " (faststart needs moov before mdat)";
}

// The decoded frames of a video as ffmpeg's per-frame MD5 lines (pts and hash; the header dropped), so
// that two videos can be compared by what a viewer sees rather than by their bytes.
inline std::string decodedFrameHashes(const std::filesystem::path& file) {
  const CommandResult r = runCommand("ffmpeg -v error -i '" + file.string() + "' -map 0:v -f framemd5 -");
  std::istringstream in(r.output);
  std::string line, out;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') out += line + "\n";
  }
  return out;
}

}  // namespace gso::testing_support
