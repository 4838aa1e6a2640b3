// Stand-ins for a video module that is not this gso's, for video_module_test.cpp: built as other-build.so (a
// gso_video_api whose table says another build) and no-entry.so (a library without gso_video_api).
#include "render/video_api.h"

#ifdef GSO_WITH_ENTRY
namespace {
const gso::render::VideoApi kOther{
    gso::render::kVideoApiVersion, gso::render::videoApiLayout(), "0.0.0-other", nullptr, nullptr, nullptr, nullptr};
}  // namespace

extern "C" __attribute__((visibility("default"))) const gso::render::VideoApi* gso_video_api() { return &kOther; }
#else
extern "C" __attribute__((visibility("default"))) int gso_something_else() { return 1; }
#endif
