// Stand-ins for a video module that is not this gso's, for video_module_test.cpp: built as other-build.so (a
// gso_video_api whose table says another build), other-interface.so (one whose interface headers differ) and
// no-entry.so (a library without gso_video_api).
#include "core/version.h"
#include "render/video_api.h"
#include "render/video_interface.h"

#ifdef GSO_WITH_ENTRY
namespace {
#ifdef GSO_OTHER_INTERFACE
const gso::render::VideoApi kOther{
    gso::render::kVideoApiVersion, "0123456789abcdef-other", gso::kGitDescribe, nullptr, nullptr, nullptr, nullptr};
#else
const gso::render::VideoApi kOther{
    gso::render::kVideoApiVersion, gso::render::kVideoInterfaceHash, "0.0.0-other", nullptr, nullptr, nullptr, nullptr};
#endif
}  // namespace

extern "C" __attribute__((visibility("default"))) const gso::render::VideoApi* gso_video_api() { return &kOther; }
#else
extern "C" __attribute__((visibility("default"))) int gso_something_else() { return 1; }
#endif
