#include "render/overlay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "golden_test_util.h"
#include "render/golden.h"

namespace gso::render {
namespace {

TEST(Overlay, ChangesPixelsInsideItsRegionsOnly) {
  for (auto [w, h] : {std::pair{1280, 720}, std::pair{640, 480}}) {
    Image img(w, h);
    for (auto& c : img.rgb) c = 128;
    const Image before = img;
    const OverlayData d = goldenOverlayData();
    drawOverlay(img, d);
    const auto regions = overlayRegions(w, h, d);
    ASSERT_EQ(regions.size(), 2u);
    for (const auto& r : regions) {
      EXPECT_GE(r.x, 0);
      EXPECT_GE(r.y, 0);
      EXPECT_LE(r.x + r.width, w);
      EXPECT_LE(r.y + r.height, h);
    }
    size_t changed_inside = 0, changed_outside = 0, inside = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const bool in = regions[0].contains(x, y) || regions[1].contains(x, y);
        const bool changed = std::memcmp(img.pixel(x, y), before.pixel(x, y), 3) != 0;
        inside += in;
        (in ? changed_inside : changed_outside) += changed;
      }
    }
    EXPECT_EQ(changed_outside, 0u) << w << "x" << h;
    // The panels are shaded as a whole, so (almost) every pixel inside changes.
    EXPECT_GT(static_cast<double>(changed_inside) / inside, 0.95) << w << "x" << h;
    // The chart panel sits on the right and takes about a third of the width.
    EXPECT_GT(regions[1].x, w / 2);
    EXPECT_GT(regions[1].width, w / 4);
  }
}

TEST(Overlay, CurvesUseTheSeriesColours) {
  Image img(1280, 720);
  OverlayData d = goldenOverlayData();
  drawOverlay(img, d);
  size_t red = 0;
  const PixelRect panel = overlayRegions(1280, 720, d)[1];
  for (int y = panel.y; y < panel.y + panel.height; ++y) {
    for (int x = panel.x; x < panel.x + panel.width; ++x) {
      const uint8_t* p = img.pixel(x, y);
      // x_1's colour; 12 levels allow for anti-aliasing blending the line's core with the panel.
      red += std::abs(p[0] - 235) <= 12 && std::abs(p[1] - 80) <= 12 && std::abs(p[2] - 60) <= 12;
    }
  }
  EXPECT_GT(red, 200u);
}

// A 25-Hz square wave sampled at 100 Hz, 1500 rows thinned to 400 samples: every-k-th thinning (k = 3)
// would keep one phase of it; the buckets keep both extremes, in time order, and the series' ends.
TEST(Overlay, ThinningKeepsEveryPeak) {
  std::vector<double> t, v;
  for (int i = 0; i < 1500; ++i) {
    t.push_back(0.01 * i);
    v.push_back((i / 2) % 2 == 0 ? 1.0 : -1.0);
  }
  Series s;
  thinSeries(t, v, 0, 1499, 400, false, s);
  ASSERT_EQ(s.t.size(), 400u);
  ASSERT_EQ(s.v.size(), 400u);
  for (size_t i = 0; i + 1 < s.t.size(); ++i) EXPECT_LE(s.t[i], s.t[i + 1]) << i;
  for (size_t i = 0; i < s.v.size(); i += 2) {
    EXPECT_EQ(std::min(s.v[i], s.v[i + 1]), -1.0) << i;
    EXPECT_EQ(std::max(s.v[i], s.v[i + 1]), 1.0) << i;
  }
  // Few enough rows are kept as they are, |v| on request, and only [first, last].
  thinSeries(t, v, 10, 19, 400, true, s);
  ASSERT_EQ(s.t.size(), 10u);
  EXPECT_EQ(s.t.front(), t[10]);
  EXPECT_EQ(s.t.back(), t[19]);
  for (double x : s.v) EXPECT_EQ(x, 1.0);
}

TEST(Overlay, RejectsAnEmptyWindow) {
  Image img(64, 64);
  OverlayData d;
  d.window_s = 0.0;
  try {
    drawOverlay(img, d);
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("window_s"), std::string::npos);
  }
}

TEST(Overlay, MatchesGolden) {
  Image img = goldenOverlayBackground();
  drawOverlay(img, goldenOverlayData());
  // OpenCV's rasteriser is integer arithmetic and exact on one build; tolerance 2 and 99.9 % allow a few
  // anti-aliased edge pixels to round differently in another OpenCV version, while a moved tick, label or
  // curve changes thousands of pixels by far more.
  testing::expectMatchesGolden(img, "overlay.png", 2, 0.999);
}

}  // namespace
}  // namespace gso::render
