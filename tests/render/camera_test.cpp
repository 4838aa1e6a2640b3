#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gso::render {
namespace {

// Tolerances: all quantities are O(1) doubles from a few arithmetic operations; 1e-9 is far above rounding.
constexpr double kTol = 1e-9;

TEST(Camera, LookAtPutsEyeAtOriginAndTargetOnNegativeZ) {
  const Eigen::Vector3d eye(1, 2, 3), target(4, -1, 0.5);
  const Eigen::Matrix4d v = lookAt(eye, target, Eigen::Vector3d::UnitZ());
  const Eigen::Vector4d e = v * Eigen::Vector4d(1, 2, 3, 1);
  EXPECT_NEAR(e.head<3>().norm(), 0.0, kTol);
  const Eigen::Vector4d t = v * Eigen::Vector4d(4, -1, 0.5, 1);
  EXPECT_NEAR(t.x(), 0.0, kTol);
  EXPECT_NEAR(t.y(), 0.0, kTol);
  EXPECT_NEAR(t.z(), -(target - eye).norm(), kTol);
}

TEST(Camera, PerspectiveMapsNearAndFarToClipRange) {
  const Eigen::Matrix4d p = perspective(M_PI / 3, 16.0 / 9.0, 0.1, 50.0);
  const Eigen::Vector4d n = p * Eigen::Vector4d(0, 0, -0.1, 1), f = p * Eigen::Vector4d(0, 0, -50.0, 1);
  EXPECT_NEAR(n.z() / n.w(), -1.0, kTol);
  EXPECT_NEAR(f.z() / f.w(), 1.0, 1e-7);
}

TEST(Camera, ChaseIsARigidOffsetFromTheFocus) {
  CameraParams c;
  c.distance = 5.0;
  c.elevation_deg = 30.0;
  c.azimuth_deg = 90.0;
  SceneDescription s;
  s.focus = {10, 20, 0.5};
  const CameraView v = cameraFor(c, s, 1.5);
  EXPECT_NEAR(v.eye.x(), 10.0, kTol);
  EXPECT_NEAR(v.eye.y(), 20.0 + 5.0 * std::cos(M_PI / 6), kTol);
  EXPECT_NEAR(v.eye.z(), 0.5 + 5.0 * std::sin(M_PI / 6), kTol);
  EXPECT_NEAR((v.target - Eigen::Vector3d(10, 20, 0.5)).norm(), 0.0, kTol);
  s.focus = {11, 20, 0.5};  // moving the robot moves the camera by the same amount
  EXPECT_NEAR(cameraFor(c, s, 1.5).eye.x(), 11.0, kTol);
}

TEST(Camera, TopLooksStraightDownWithYUp) {
  CameraParams c;
  c.mode = CameraMode::Top;
  c.distance = 7.0;
  SceneDescription s;
  s.focus = {1, 2, 0.5};
  const CameraView v = cameraFor(c, s, 1.0);
  EXPECT_NEAR((v.eye - Eigen::Vector3d(1, 2, 7.5)).norm(), 0.0, kTol);
  // A point north (+y) of the focus appears above the image centre.
  const Eigen::Vector4d p = v.viewProjection() * Eigen::Vector4d(1, 3, 0.5, 1);
  EXPECT_GT(p.y() / p.w(), 0.0);
  EXPECT_NEAR(p.x() / p.w(), 0.0, kTol);
}

TEST(Camera, FixedUsesEyeAndTarget) {
  CameraParams c;
  c.mode = CameraMode::Fixed;
  c.eye = {3, 0, 1};
  c.target = {0, 0, 1};
  const CameraView v = cameraFor(c, SceneDescription{}, 1.0);
  EXPECT_NEAR((v.eye - Eigen::Vector3d(3, 0, 1)).norm(), 0.0, kTol);
}

TEST(Camera, SegmentModelMatrixMapsUnitCylinderEndsToEndPoints) {
  Primitive p;
  p.shape = Primitive::Shape::Segment;
  p.a = {1, 1, 1};
  p.b = {1, 3, 1};
  p.radius = 0.01;
  const Eigen::Matrix4d m = modelMatrix(p);
  const Eigen::Vector4d a = m * Eigen::Vector4d(0, 0, -1, 1), b = m * Eigen::Vector4d(0, 0, 1, 1);
  EXPECT_NEAR((a.head<3>() - Eigen::Vector3d(1, 1, 1)).norm(), 0.0, kTol);
  EXPECT_NEAR((b.head<3>() - Eigen::Vector3d(1, 3, 1)).norm(), 0.0, kTol);
  EXPECT_NEAR((m * Eigen::Vector4d(1, 0, 0, 0)).norm(), 0.01, kTol);
}

TEST(Camera, CylinderModelMatrixScalesAlongLocalZ) {
  Primitive p;
  p.shape = Primitive::Shape::Cylinder;
  p.radius = 0.5;
  p.half_length = 0.5;
  p.pose.q = {std::cos(M_PI / 4), std::sin(M_PI / 4), 0, 0};  // 90 degrees about x: local z -> world -y
  const Eigen::Vector4d top = modelMatrix(p) * Eigen::Vector4d(0, 0, 1, 1);
  EXPECT_NEAR((top.head<3>() - Eigen::Vector3d(0, -0.5, 0)).norm(), 0.0, kTol);
}

}  // namespace
}  // namespace gso::render
