// Strip charts and a header line drawn into a frame with OpenCV (anti-aliased lines) and DejaVu Sans (text.h).
// The charts read the same recorded series as the figures, so an overlay is regenerable from run data.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "render/image.h"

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

struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool contains(int px, int py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

// The rectangles drawOverlay() may change: the header box (first) and the chart panel (second, absent
// without charts). Exposed for tests and for callers that want to keep other content clear of them.
std::vector<PixelRect> overlayRegions(int width, int height, const OverlayData& data);

// Fills `out` with samples [first, last] of (t, v), |v| when `absolute`, reusing its storage. At most
// `max_points` (>= 2) samples are kept: beyond that the rows are cut into max_points / 2 buckets and each
// keeps its smallest and largest value in time order, so that a thinned curve keeps every peak a pixel
// column would show (plain every-k-th thinning aliases a signal faster than the thinned rate).
void thinSeries(const std::vector<double>& t, const std::vector<double>& v, size_t first, size_t last,
                size_t max_points, bool absolute, Series& out);

// Draws the header at the top left and the charts stacked in a semi-transparent panel on the right third.
void drawOverlay(Image& image, const OverlayData& data);

}  // namespace gso::render
