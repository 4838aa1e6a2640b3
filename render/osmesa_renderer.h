// The OSMesa (llvmpipe) frame renderer: core-profile GL 3.3, GLSL programs from shaders/, shadow-mapped
// directional light, procedural ground, translucent robot shells, MSAA or supersampling. GL headers stay in
// the .cpp files so users of this header need no GL.
#pragma once

#include <memory>
#include <string>

#include "render/frame_renderer.h"

namespace gso::render {

class OsmesaRenderer : public FrameRenderer {
 public:
  // Throws GlError when GL fails (context, shaders, framebuffers), UserError for settings GL cannot meet
  // (msaa above GL_MAX_SAMPLES). Nothing is left allocated when it throws.
  explicit OsmesaRenderer(const RenderParams& params);
  ~OsmesaRenderer() override;
  OsmesaRenderer(const OsmesaRenderer&) = delete;
  OsmesaRenderer& operator=(const OsmesaRenderer&) = delete;

  void render(const SceneDescription& scene, const TrailPoints& trail, Image& out) override;
  std::string description() const override;
  const RenderParams& params() const override;
  // OSMesa contexts created and not yet destroyed, over all renderers: lets tests see that every failure
  // path frees its context.
  static int liveContexts();

  // Clears the four quadrants of the render target to kQuadrantColors (top-left, top-right, bottom-left,
  // bottom-right as seen in the image) with scissored glClear, one pixel at image (1, 0) to kMarkerColor, and
  // reads back through the same resolve and readback path as render(): the exact readback test uses it.
  static constexpr unsigned char kQuadrantColors[4][3] = {{200, 40, 10}, {20, 180, 60}, {30, 70, 220}, {250, 250, 5}};
  static constexpr unsigned char kMarkerColor[3] = {1, 2, 3};
  void renderTestPattern(Image& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gso::render
