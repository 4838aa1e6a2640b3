// The one symbol the video module exports (the static libraries linked into it are kept local: CMakeLists.txt).
#include "render/video_api.h"

extern "C" __attribute__((visibility("default"))) const gso::render::VideoApi* gso_video_api() {
  return &gso::render::builtinVideoApi();
}
