// Opening the video module (gso-video.so, video_api.h) with dlopen, once per process, when something is to be
// filmed. Nothing else of the program loads GL, OpenCV or FFmpeg.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "render/video_api.h"

namespace gso::render {

// The module cannot be used: none of its places holds it, the file is not a loadable library (or one of its
// libraries is missing), it exports no gso_video_api, or it was built from other sources. The message names the
// file and the cause. The program exits 4, as for a failing renderer.
class VideoModuleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file name of the module.
inline constexpr const char* kVideoModuleFile = "gso-video.so";

// The first of `places` (absolute paths of the module, in order of preference) that is a regular file, or empty.
// Loads nothing: what `gso --version` reports.
std::string findVideoModule(const std::vector<std::string>& places);

// The table of the module at the first of `places` that exists, loaded with dlopen (every symbol bound at once)
// and checked: its version, layout and build must be this program's. The first successful call loads it; later
// calls return the same table, and it is never unloaded (the objects it makes may outlive any caller).
// Thread-safe. Throws VideoModuleError.
const VideoApi& loadVideoModule(const std::vector<std::string>& places);

}  // namespace gso::render
