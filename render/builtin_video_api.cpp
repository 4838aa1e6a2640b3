#include "core/version.h"
#include "render/golden.h"
#include "render/overlay.h"
#include "render/renderers.h"
#include "render/video_api.h"
#include "render/video_encoder.h"
#include "render/video_interface.h"

namespace gso::render {

namespace {

std::unique_ptr<VideoWriter> openVideo(const std::string& path, double fps, int width, int height,
                                       const EncoderParams& params) {
  return std::make_unique<VideoEncoder>(path, fps, width, height, params);
}

}  // namespace

const VideoApi& builtinVideoApi() {
  static const VideoApi api{kVideoApiVersion, kVideoInterfaceHash, kGitDescribe, &makeRenderer,
                            &openVideo,       &drawOverlay,        &writePng};
  return api;
}

}  // namespace gso::render
