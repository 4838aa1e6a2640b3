// The frame renderers: the OSMesa one (osmesa_renderer.h) and a null one, made by makeRenderer(). Part of the
// video module; the program reaches them through render/video_api.h.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "render/frame_renderer.h"

namespace gso::render {

// Fills a plain background and records what it was asked to draw; lets the loop, the encoder and the CLI be
// tested without OSMesa.
class NullRenderer : public FrameRenderer {
 public:
  static constexpr std::array<uint8_t, 3> kBackground{96, 112, 128};

  explicit NullRenderer(const RenderParams& params);
  void render(const SceneDescription& scene, const TrailPoints& trail, Image& out) override;
  std::string description() const override { return "null renderer"; }
  const RenderParams& params() const override { return params_; }

  int calls() const { return calls_; }
  double lastTime() const { return last_time_; }
  size_t lastPrimitiveCount() const { return last_primitives_; }
  size_t lastTrailCount() const { return last_trail_; }

 private:
  RenderParams params_;
  int calls_ = 0;
  double last_time_ = 0.0;
  size_t last_primitives_ = 0;
  size_t last_trail_ = 0;
};

// Validates `params` (UserError naming the field) and creates the OSMesa renderer, or the NullRenderer when
// `null_renderer` is set. Throws UserError("... built without OSMesa") when GL is asked for but not compiled
// in.
std::unique_ptr<FrameRenderer> makeRenderer(const RenderParams& params, bool null_renderer = false);

}  // namespace gso::render
