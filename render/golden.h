// The renderer's side of the golden images (GUIDE.md habit 6): the canonical trail, overlay and render
// parameters, image comparison and PNG I/O. The robots in the golden scenes come from the physics module's
// robot descriptions (src/experiment/golden_scenes.h, which also regenerates tests/golden/).
#pragma once

#include <array>
#include <string>

#include "core/scene_description.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/overlay.h"
#include "render/render_params.h"

namespace gso::render {

TrailPoints goldenTrail();          // an arc ending under the golden Sphere
OverlayData goldenOverlayData();    // three charts of synthetic sine series
RenderParams goldenRenderParams();  // 320 x 240, shadows, 4x MSAA, chase camera
constexpr int kGoldenOverlayWidth = 640, kGoldenOverlayHeight = 360;
Image goldenOverlayBackground();  // a plain gradient the overlay golden is drawn onto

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
