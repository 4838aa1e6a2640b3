#include "render/renderers.h"

#include "core/error.h"
#ifdef GSO_HAVE_OSMESA
#include "render/osmesa_renderer.h"
#endif

namespace gso::render {

NullRenderer::NullRenderer(const RenderParams& params) : params_(params) { validate(params_); }

void NullRenderer::render(const SceneDescription& scene, const TrailPoints& trail, Image& out) {
  out.resize(params_.width, params_.height);
  for (size_t i = 0; i < out.rgb.size(); i += 3) {
    out.rgb[i] = kBackground[0];
    out.rgb[i + 1] = kBackground[1];
    out.rgb[i + 2] = kBackground[2];
  }
  ++calls_;
  last_time_ = scene.time;
  last_primitives_ = scene.primitives.size();
  last_trail_ = trail.size();
}

std::unique_ptr<FrameRenderer> makeRenderer(const RenderParams& params, bool null_renderer) {
  validate(params);
  if (null_renderer) return std::make_unique<NullRenderer>(params);
#ifdef GSO_HAVE_OSMESA
  return std::make_unique<OsmesaRenderer>(params);
#else
  throw UserError(
      "render: the GL frame renderer is not available: gso was built without OSMesa "
      "(GSO_WITH_OSMESA=OFF); use the null renderer or rebuild");
#endif
}

}  // namespace gso::render
