// What the overlay draws: strip charts of recorded series and a header, as plain data. GL- and OpenCV-free, so
// that the program fills it (run/video.cpp) without loading the video module, which draws it (overlay.h).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gso::render {

struct Series {
  std::string name;                // legend text, e.g. "x_1"
  std::array<uint8_t, 3> color{};  // RGB
  std::vector<double> t, v;        // samples, t ascending [s]
};

struct Chart {
  std::string title;                // e.g. "sensors"
  std::string y_label;              // unit or symbol, e.g. "x_i [m]"
  double y_min = 0.0, y_max = 0.0;  // fixed y range; automatic from the visible samples when equal
  std::vector<Series> series;
};

struct OverlayData {
  std::string header;      // scene, seed, simulated time, reward; '\n' separates lines
  double t_now = 0.0;      // [s] right edge of the time window
  double window_s = 30.0;  // [s] visible span, > 0
  std::vector<Chart> charts;
};

// Fills `out` with samples [first, last] of (t, v), |v| when `absolute`, reusing its storage. At most
// `max_points` (>= 2) samples are kept: beyond that the rows are cut into max_points / 2 buckets and each
// keeps its smallest and largest value in time order, so that a thinned curve keeps every peak a pixel
// column would show (plain every-k-th thinning aliases a signal faster than the thinned rate).
void thinSeries(const std::vector<double>& t, const std::vector<double>& v, size_t first, size_t last,
                size_t max_points, bool absolute, Series& out);

}  // namespace gso::render
