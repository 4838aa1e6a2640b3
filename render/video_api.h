// The video module's interface: everything gso films with, as one table of functions. The module (gso-video.so:
// the renderers, the overlay, the encoder and the PNG writer, with GL, OpenCV and FFmpeg) exports one C function,
// gso_video_api, that returns it. The program opens the module with dlopen only to film (video_module.h), so that
// a command that draws nothing loads none of those libraries; a program that links the renderer itself (its
// tests, a benchmark) takes builtinVideoApi() instead. GL-, OpenCV- and libav-free.
#pragma once

#include <memory>
#include <string>

#include "core/scene_description.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/overlay_data.h"
#include "render/render_params.h"
#include "render/video_writer.h"

namespace gso::render {

// Raised whenever the table changes; a module of another version is refused.
inline constexpr int kVideoApiVersion = 1;

struct VideoApi {
  // These three stay first in every version, so that a program reads them from any module.
  int version;            // kVideoApiVersion of the module's sources
  const char* interface;  // kVideoInterfaceHash of the module's build: the SHA-256 of the interface's headers
  const char* build;      // gso::kGitDescribe of the module's build

  // Validates `params` (UserError naming the field) and creates the OSMesa renderer, or the null renderer (a
  // plain background) when `null_renderer` is set. Throws GlError when GL fails.
  std::unique_ptr<FrameRenderer> (*make_renderer)(const RenderParams& params, bool null_renderer);
  // An MP4 file being written at `path` (under a partial name until finish()): video_encoder.h's VideoEncoder.
  // Throws UserError for bad settings (checkVideoSettings) or an unwritable path, VideoEncoderError when libav
  // cannot open the encoder or the file.
  std::unique_ptr<VideoWriter> (*open_video)(const std::string& path, double fps, int width, int height,
                                             const EncoderParams& params);
  // Draws the header and strip charts into `image` (overlay.h).
  void (*draw_overlay)(Image& image, const OverlayData& data);
  // Writes `image` as a PNG file; false when it cannot be written (golden.h).
  bool (*write_png)(const std::string& path, const Image& image);
};

// The table of the renderer linked into this program (gso_render). The module returns it from gso_video_api.
const VideoApi& builtinVideoApi();

// The name of the module's one exported function, of type VideoApiEntry.
inline constexpr const char* kVideoApiSymbol = "gso_video_api";
using VideoApiEntry = const VideoApi* (*)();

}  // namespace gso::render
