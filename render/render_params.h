// Constant parameters of the frame renderer, its camera and the videos made with them, with their defaults:
// the one place a default is written (src/scene registers every field as a `video.*` key with unit, range and
// description). validate() throws UserError naming the field and the value. Standard library only, so the
// scene module can bind these fields without seeing GL or OpenCV.
#pragma once

#include <array>
#include <string>

namespace gso::render {

enum class CameraMode {
  Chase,  // a rigid offset from SceneDescription::focus (no yaw following: each frame is a function of the scene)
  Fixed,  // from eye to target
  Top,    // straight down onto the focus from `distance`
};

// The camera's ranges, which the renderer's validate() checks and the scene's video keys register: one place each.
struct CameraRange {
  double lo, hi;
};
inline constexpr CameraRange kCameraDistance{0.1, 1000.0};   // [m]
inline constexpr CameraRange kCameraElevation{-89.0, 89.0};  // [deg]
inline constexpr CameraRange kCameraAzimuth{-360.0, 360.0};  // [deg]
inline constexpr CameraRange kCameraFov{5.0, 150.0};         // [deg]

struct CameraParams {
  CameraMode mode = CameraMode::Chase;
  double distance = 4.0;                    // [m] eye to target, chase and top, kCameraDistance
  double elevation_deg = 25.0;              // [deg] chase, [-89, 89]
  double azimuth_deg = -60.0;               // [deg] chase, angle of the eye about world z from +x
  double fov_deg = 45.0;                    // [deg] vertical field of view, [5, 150]
  std::array<double, 3> eye{4, -4, 2.5};    // [m] fixed mode
  std::array<double, 3> target{0, 0, 0.5};  // [m] fixed mode
};

struct RenderParams {
  int width = 1280;  // [px] [16, 7680]
  int height = 720;  // [px] [16, 4320]
  bool shadows = true;
  // Samples per pixel: 0 (off), 2, 4 or 8. Off by default: on llvmpipe 2x and 4x cost the same, about 45 %
  // of the frame rate (bench/video); `video.msaa=4` is the full-quality look.
  int msaa = 0;
  int supersample = 1;  // 1 (off) or 2: render at twice the size and box-filter down
  bool trail = true;
  CameraParams camera;
};

enum class Codec {
  Avc1,  // H.264 through libx264 (falls back to mp4v with a warning where libavcodec lacks libx264)
  Mp4v,  // MPEG-4 part 2 (libavcodec's own encoder): the fallback
};
// The FourCC name of a codec ("avc1", "mp4v").
const char* codecName(Codec c);

// libx264's speed presets, fastest first: the values video.preset accepts.
inline constexpr const char* kX264Presets[] = {"ultrafast", "superfast", "veryfast", "faster",  "fast",
                                               "medium",    "slow",      "slower",   "veryslow"};

// How frames become a file: the encoder's speed/quality trade-off. The file is always MP4 with the index
// (moov) in front, 4:2:0 chroma and BT.709 colour tags, so that browsers play it as it downloads.
struct EncoderParams {
  Codec codec = Codec::Avc1;
  // H.264: a libx264 preset (kX264Presets). ultrafast keeps 720p filming ahead of MuJoCo's bare render;
  // superfast makes files 2.4x smaller at 2-9 % fewer frames per second (bench/video, README).
  std::string preset = "ultrafast";
  int crf = 23;                    // H.264: constant rate factor, 0 (lossless) .. 51; lower is better
  double keyframe_interval = 2.0;  // [s] between keyframes (seeking granularity), (0, 60]
  int threads = 2;                 // H.264: libx264 threads, 1..16; fixed so that a file is the same anywhere
  int mp4v_quantiser = 3;          // mp4v: fixed quantiser 1 (best) .. 31
};

enum class RendererKind {
  OSMesa,  // llvmpipe through OSMesa: the pictures
  Null,    // a plain background, no GL: tests the rest of the video pipeline anywhere
};

// How a recorded run is filmed (gso run --video, gso render): the renderer's parameters and the video's.
struct VideoParams {
  RenderParams render;
  RendererKind renderer = RendererKind::OSMesa;
  double fps = 30.0;            // video frames per second
  double playback_speed = 1.0;  // simulated seconds per video second
  double start = 0.0;           // [s] simulated time of the first frame
  double end = 0.0;             // [s] of the last frame; 0 = the end of the run
  EncoderParams encoder;
  double trail_seconds = 20.0;  // [s] of path drawn behind the robot
  bool overlay = true;          // strip charts and a header
  double window = 30.0;         // [s] time window of the strip charts
};

void validate(const CameraParams& p);
void validate(const RenderParams& p);
// Throws UserError naming the video.* field and its value.
void validate(const EncoderParams& p);
// What an encoder checks of its settings before it opens a file: validate(params), fps in (0, 240], a size in
// [16, 7680] x [16, 4320] and even (4:2:0 chroma). Throws UserError naming the value.
void checkVideoSettings(double fps, int width, int height, const EncoderParams& params);

}  // namespace gso::render
