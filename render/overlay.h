// Strip charts and a header line drawn into a frame with OpenCV (anti-aliased lines) and DejaVu Sans (text.h).
// The charts read the same recorded series as the figures, so an overlay is regenerable from run data.
#pragma once

#include <vector>

#include "render/image.h"
#include "render/overlay_data.h"

namespace gso::render {

struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool contains(int px, int py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

// The rectangles drawOverlay() may change: the header box (first) and the chart panel (second, absent
// without charts). Exposed for tests and for callers that want to keep other content clear of them.
std::vector<PixelRect> overlayRegions(int width, int height, const OverlayData& data);

// Draws the header at the top left and the charts stacked in a semi-transparent panel on the right third.
void drawOverlay(Image& image, const OverlayData& data);

}  // namespace gso::render
