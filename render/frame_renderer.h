// The interface the experiment loop talks to: one SceneDescription in, one Image out. GL-free: the renderers
// themselves (renderers.h) live in the video module, which the program loads only to film (video_api.h).
#pragma once

#include <array>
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

}  // namespace gso::render
