// Constant parameters of the frame renderer and its camera. Every field has its unit and valid range;
// validate() throws UserError naming the field and the value.
#pragma once

#include <array>
#include <string>

namespace gso::render {

struct CameraParams {
  // "chase": a rigid offset from SceneDescription::focus (no yaw following, so every frame is a pure function
  // of the scene); "fixed": eye and target below; "top": straight down onto the focus from `distance`.
  std::string mode = "chase";
  double distance = 4.0;                    // [m] eye to target, chase and top, (0, 1000]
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
  int msaa = 4;         // samples per pixel: 0 (off), 2, 4 or 8
  int supersample = 1;  // 1 (off) or 2: render at twice the size and box-filter down
  bool trail = true;
  CameraParams camera;
};

void validate(const CameraParams& p);
void validate(const RenderParams& p);

}  // namespace gso::render
