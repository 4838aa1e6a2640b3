// File helpers shared by the tests that run whole programs and batches.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace gso::testing_support {

// A fresh, empty directory under the test temp dir; '/' in the name (parameterised tests) becomes '_'.
inline std::filesystem::path freshDir(const std::string& prefix, std::string name) {
  std::replace(name.begin(), name.end(), '/', '_');
  const std::filesystem::path d = std::filesystem::path(::testing::TempDir()) / (prefix + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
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

}  // namespace gso::testing_support
