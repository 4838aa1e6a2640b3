// Films a recorded run: the robot from the trace's poses and slider positions, with strip charts of its
// sensors, phi of C and speed (or omega_z under the spin reward). `gso run --video` and `gso render`
// both come here, so a video is always regenerable from run data alone.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "render/video_api.h"
#include "scene/scene_params.h"

namespace gso::run {

struct VideoOptions {
  std::string out_file;                // default: RUN_DIR/video.mp4
  std::vector<std::string> overrides;  // "video.camera=top" etc., applied over the run's parameters
  bool progress = false;
};

struct VideoResult {
  std::string file;
  long long frames = 0;
  double video_seconds = 0.0;  // frames / fps
  double wall_time = 0.0;      // [s]
  std::string renderer;        // GL_RENDERER | GL_VERSION, or "null renderer"
  std::string codec;           // as opened (avc1, or mp4v after a fallback)
};

// What films: the renderer, overlay and encoder of the loaded video module, or render::builtinVideoApi(). Asked for
// only once there is something to film, so that a bad directory or setting is reported as such first.
using VideoSource = std::function<const render::VideoApi&()>;

// Films with `video`'s renderer, overlay and encoder. Throws UserError when the directory holds no complete run, or
// for bad video parameters (both before `video` is asked for).
VideoResult renderRunVideo(const std::string& run_dir, const VideoOptions& options, const VideoSource& video);

// Every check of the scene's video.* settings that needs no recording (the renderer's and the encoder's
// parameters, the window against the run's duration, the number of frames), so that `gso run --video` refuses
// them before it simulates (renderRunVideo makes them against the recording itself). Throws UserError naming the
// key and value.
void checkFilming(const SceneParams& params);

}  // namespace gso::run
