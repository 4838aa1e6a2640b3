// A one-line progress bar on stderr, shown only when stderr is a terminal.
#pragma once

#include <chrono>
#include <string>

namespace gso {

class ProgressBar {
 public:
  ProgressBar(bool enabled, double total, std::string unit_label);
  // Redraws at most ~5 times a second.
  void update(double done, const std::string& extra = "");
  void finish();
  static bool stderrIsTerminal();

 private:
  bool enabled_;
  double total_;
  std::string label_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace gso
