#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace gso {

bool ProgressBar::stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(bool enabled, double total, std::string unit_label)
    : enabled_(enabled),
      total_(total),
      label_(std::move(unit_label)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressBar::update(double done, const std::string& extra) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = total_ > 0 ? std::min(1.0, done / total_) : 1.0;
  const int width = 30, filled = static_cast<int>(fraction * width);
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0.0;
  std::string bar(filled, '=');
  bar.resize(width, ' ');
  std::fprintf(stderr, "\r[%s] %5.1f%%  %s  ETA %d:%02d %s\033[K", bar.c_str(), 100 * fraction,
               fmt::format("{:.1f}/{:.1f} {}", done, total_, label_).c_str(), static_cast<int>(eta) / 60,
               static_cast<int>(eta) % 60, extra.c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace gso
