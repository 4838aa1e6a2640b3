// What the golden images draw besides the robots: the canonical trail, overlay and render parameters. Plain data,
// GL- and OpenCV-free, so that `gso golden --update` builds it without the video module, which draws it.
#pragma once

#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/overlay_data.h"
#include "render/render_params.h"

namespace gso::render {

TrailPoints goldenTrail();          // an arc ending under the golden Sphere
OverlayData goldenOverlayData();    // three charts of synthetic sine series
RenderParams goldenRenderParams();  // 320 x 240, shadows, 4x MSAA, chase camera
constexpr int kGoldenOverlayWidth = 640, kGoldenOverlayHeight = 360;
Image goldenOverlayBackground();  // a plain gradient the overlay golden is drawn onto

}  // namespace gso::render
