// The renderer's side of the golden images (CONTRIBUTING.md, habit 6): image comparison and PNG I/O. What the goldens
// draw is in golden_data.h; the robots in the golden scenes come from the physics module's robot descriptions
// (src/run/golden_scenes.h, which also regenerates tests/golden/).
#pragma once

#include <array>
#include <string>

#include "render/golden_data.h"
#include "render/image.h"

namespace gso::render {

struct ImageCompare {
  double fraction_ok = 0.0;  // pixels whose three channels all differ by <= tolerance
  int max_diff = 0;          // largest channel difference anywhere
  bool same_size = false;
};
ImageCompare compareImages(const Image& a, const Image& b, int channel_tolerance);

// PNG I/O of RGB images (converted to OpenCV's BGR on the way). writePng returns false on failure;
// readPng throws UserError naming the path when the file is missing or unreadable.
bool writePng(const std::string& path, const Image& image);
Image readPng(const std::string& path);
// Amplified per-pixel difference (max channel difference times 8, clamped), red where above tolerance.
void writeDiffImage(const std::string& path, const Image& a, const Image& b, int channel_tolerance);

}  // namespace gso::render
