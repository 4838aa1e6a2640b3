#include "render/render_params.h"

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace gso::render {
namespace {

// Throws UserError "<module>: <field> = <value> is out of range [lo, hi]" unless lo <= value <= hi.
template <typename T>
void requireRange(const char* module, const char* field, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream s;
    s << module << ": " << field << " = " << value << " is out of range [" << lo << ", " << hi << "]";
    throw UserError(s.str());
  }
}

}  // namespace

const char* codecName(Codec c) { return c == Codec::Mp4v ? "mp4v" : "avc1"; }

void validate(const EncoderParams& p) {
  bool known = false;
  std::string presets;
  for (const char* name : kX264Presets) {
    known = known || p.preset == name;
    presets += presets.empty() ? name : std::string(", ") + name;
  }
  if (!known) throw UserError("video: preset = '" + p.preset + "' is unknown (expected one of " + presets + ")");
  requireRange("video", "crf", p.crf, 0, 51);
  if (!(p.keyframe_interval > 0.0 && p.keyframe_interval <= 60.0)) {
    std::ostringstream s;
    s << "video: keyframe_interval = " << p.keyframe_interval << " s is out of range (0, 60]";
    throw UserError(s.str());
  }
  requireRange("video", "encoder_threads", p.threads, 1, 16);
  requireRange("video", "mp4v_quantiser", p.mp4v_quantiser, 1, 31);
}

void validate(const CameraParams& p) {
  requireRange("render", "camera.distance", p.distance, kCameraDistance.lo, kCameraDistance.hi);
  requireRange("render", "camera.elevation_deg", p.elevation_deg, kCameraElevation.lo, kCameraElevation.hi);
  requireRange("render", "camera.azimuth_deg", p.azimuth_deg, kCameraAzimuth.lo, kCameraAzimuth.hi);
  requireRange("render", "camera.fov_deg", p.fov_deg, kCameraFov.lo, kCameraFov.hi);
  if (p.mode == CameraMode::Fixed) {
    const double dx = p.eye[0] - p.target[0], dy = p.eye[1] - p.target[1], dz = p.eye[2] - p.target[2];
    if (std::sqrt(dx * dx + dy * dy + dz * dz) < 1e-6) {
      throw UserError("render: camera.eye equals camera.target in fixed mode");
    }
    if (std::abs(dz) > 0.9999 * std::sqrt(dx * dx + dy * dy + dz * dz)) {
      throw UserError(
          "render: camera.eye is straight above or below camera.target in fixed mode; "
          "use mode 'top' for a view from above");
    }
  }
}

void validate(const RenderParams& p) {
  requireRange("render", "width", p.width, 16, 7680);
  requireRange("render", "height", p.height, 16, 4320);
  if (p.msaa != 0 && p.msaa != 2 && p.msaa != 4 && p.msaa != 8) {
    throw UserError("render: msaa = " + std::to_string(p.msaa) + " is not one of 0, 2, 4, 8");
  }
  if (p.supersample != 1 && p.supersample != 2) {
    throw UserError("render: supersample = " + std::to_string(p.supersample) + " is not 1 or 2");
  }
  if (p.supersample > 1 && p.msaa > 0) {
    throw UserError("render: supersample = 2 needs msaa = 0 (got msaa = " + std::to_string(p.msaa) +
                    "): choose one anti-aliasing method");
  }
  validate(p.camera);
}

void checkVideoSettings(double fps, int width, int height, const EncoderParams& params) {
  validate(params);
  if (!(fps > 0.0 && fps <= 240.0)) {
    std::ostringstream s;
    s << "video: fps = " << fps << " is out of range (0, 240]";
    throw UserError(s.str());
  }
  if (width < 16 || width > 7680 || height < 16 || height > 4320) {
    throw UserError("video: resolution " + std::to_string(width) + "x" + std::to_string(height) +
                    " is out of range [16, 7680] x [16, 4320]");
  }
  if (width % 2 != 0 || height % 2 != 0) {
    throw UserError("video: resolution " + std::to_string(width) + "x" + std::to_string(height) +
                    " must be even in both directions (4:2:0 chroma)");
  }
}

}  // namespace gso::render
