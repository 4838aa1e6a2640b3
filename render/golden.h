// Canonical scenes for golden images and benchmarks, image comparison and PNG I/O, and the explicit
// regeneration of tests/golden/ (GUIDE.md habit 6; `gso golden --update` calls updateGoldenImages).
#pragma once

#include <array>
#include <string>

#include "core/scene_description.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/overlay.h"
#include "render/render_params.h"

namespace gso::render {

// The Sphere robot as the physics would describe it: translucent shell (r = 0.5 m), three 1 kg masses on
// sliders along the body's x, y, z axes at `slider` [m] from the centre, and the three slider axes.
SceneDescription sphereRobotScene(const Pose& shell, const std::array<double, 3>& slider, double time = 0.0);
// The Barrel: translucent cylinder r = 0.5 m, length 1 m (axis = body z), two masses on sliders along body x
// and y at `slider` [m], with their axes.
SceneDescription barrelRobotScene(const Pose& body, const std::array<double, 2>& slider, double time = 0.0);

SceneDescription goldenSphereScene();  // tilted Sphere, masses displaced
SceneDescription goldenBarrelScene();  // Barrel lying on the ground, rolled by 30 degrees
TrailPoints goldenTrail();             // an arc ending under the golden Sphere
OverlayData goldenOverlayData();       // three charts of synthetic sine series
RenderParams goldenRenderParams();     // 320 x 240, shadows, 4x MSAA, chase camera
constexpr int kGoldenOverlayWidth = 640, kGoldenOverlayHeight = 360;
Image goldenOverlayBackground();  // a plain gradient the overlay golden is drawn onto

struct ImageCompare {
  double fraction_ok = 0.0;  // pixels whose three channels all differ by <= tolerance
  int max_diff = 0;          // largest channel difference anywhere
  bool same_size = false;
};
ImageCompare compareImages(const Image& a, const Image& b, int channel_tolerance);

// PNG I/O of RGB images (converted to OpenCV's BGR on the way). writePng returns false on failure;
// readPng throws UserError naming the path when the file is missing or unreadable.
bool writePng(const std::string& path, const Image& image);
Image readPng(const std::string& path);
// Amplified per-pixel difference (max channel difference times 8, clamped), red where above tolerance.
void writeDiffImage(const std::string& path, const Image& a, const Image& b, int channel_tolerance);

// Renders the goldens with the GL renderer and writes sphere.png, barrel.png, overlay.png and
// MESA_VERSION.txt into golden_dir. Returns the number of images written. Throws UserError without OSMesa.
int updateGoldenImages(const std::string& golden_dir);

}  // namespace gso::render
