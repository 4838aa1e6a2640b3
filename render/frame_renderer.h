// The interface the experiment loop talks to: one SceneDescription in, one Image out.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene_description.h"
#include "render/image.h"
#include "render/render_params.h"

namespace gso::render {

using TrailPoints = std::vector<std::array<double, 3>>;  // world positions, oldest first [m]

// The GL machinery failed: no context, a shader that does not compile or link, a GL error code, an incomplete
// framebuffer. The message names the call or program and carries the GL code or the info log. Declared here,
// GL-free, because callers of makeRenderer() catch it without including GL.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // Draws one frame of `scene`; `trail` is the recent path (ignored when RenderParams::trail is off).
  // `out` is resized to the configured width x height.
  virtual void render(const SceneDescription& scene, const TrailPoints& trail, Image& out) = 0;
  // Which implementation draws, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) | 4.5 (Core Profile) Mesa 22.3.6".
  virtual std::string description() const = 0;
  virtual const RenderParams& params() const = 0;
};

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
