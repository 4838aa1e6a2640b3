#include "render/render_params.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace gso::render {
namespace {

std::string errorOf(const RenderParams& p) {
  try {
    validate(p);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(RenderParams, DefaultsAreValid) { EXPECT_EQ(errorOf(RenderParams{}), ""); }

TEST(RenderParams, ResolutionOutOfRangeNamesFieldAndValue) {
  RenderParams p;
  p.width = 0;
  EXPECT_EQ(errorOf(p), "render: width = 0 is out of range [16, 7680]");
  p.width = 1280;
  p.height = 5000;
  EXPECT_EQ(errorOf(p), "render: height = 5000 is out of range [16, 4320]");
}

// The renderer takes the camera ranges the scene's video keys register (kCameraDistance ...): a distance the
// scene refuses, the renderer refuses too.
TEST(RenderParams, CameraRangesAreTheScenesKeys) {
  RenderParams p;
  p.camera.distance = 0.05;
  EXPECT_EQ(errorOf(p), "render: camera.distance = 0.05 is out of range [0.1, 1000]");
  p.camera.distance = kCameraDistance.lo;
  EXPECT_EQ(errorOf(p), "");
  p.camera.fov_deg = kCameraFov.hi + 1;
  EXPECT_NE(errorOf(p).find("camera.fov_deg"), std::string::npos);
}

TEST(RenderParams, AntiAliasingChoices) {
  RenderParams p;
  p.msaa = 3;
  EXPECT_EQ(errorOf(p), "render: msaa = 3 is not one of 0, 2, 4, 8");
  p.msaa = 4;
  p.supersample = 2;
  EXPECT_NE(errorOf(p).find("supersample = 2 needs msaa = 0"), std::string::npos);
  p.msaa = 0;
  EXPECT_EQ(errorOf(p), "");
}

TEST(RenderParams, CameraFields) {
  RenderParams p;
  p.camera.fov_deg = 200;
  EXPECT_EQ(errorOf(p), "render: camera.fov_deg = 200 is out of range [5, 150]");
  p.camera.fov_deg = 45;
  p.camera.mode = CameraMode::Fixed;
  p.camera.eye = p.camera.target;
  EXPECT_EQ(errorOf(p), "render: camera.eye equals camera.target in fixed mode");
}

}  // namespace
}  // namespace gso::render
