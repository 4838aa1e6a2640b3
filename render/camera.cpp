#include "render/camera.h"

#include <cmath>

namespace gso::render {
namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

Eigen::Matrix4d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d perspective(double fov_y_rad, double aspect, double z_near, double z_far) {
  const double t = 1.0 / std::tan(0.5 * fov_y_rad);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (z_far + z_near) / (z_near - z_far);
  m(2, 3) = 2.0 * z_far * z_near / (z_near - z_far);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Matrix4d orthographic(double left, double right, double bottom, double top, double z_near, double z_far) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2.0 / (right - left);
  m(1, 1) = 2.0 / (top - bottom);
  m(2, 2) = -2.0 / (z_far - z_near);
  m(0, 3) = -(right + left) / (right - left);
  m(1, 3) = -(top + bottom) / (top - bottom);
  m(2, 3) = -(z_far + z_near) / (z_far - z_near);
  return m;
}

CameraView cameraFor(const CameraParams& p, const SceneDescription& scene, double aspect) {
  CameraView c;
  const Eigen::Vector3d focus = vec(scene.focus);
  if (p.mode == CameraMode::Fixed) {
    c.eye = vec(p.eye);
    c.target = vec(p.target);
    c.up = Eigen::Vector3d::UnitZ();
  } else if (p.mode == CameraMode::Top) {
    c.target = focus;
    c.eye = focus + Eigen::Vector3d(0, 0, p.distance);
    c.up = Eigen::Vector3d::UnitY();  // +y points up in the image, +x to the right: a map view
  } else {
    const double el = p.elevation_deg * kDegToRad, az = p.azimuth_deg * kDegToRad;
    c.target = focus;
    c.eye =
        focus + p.distance * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    c.up = Eigen::Vector3d::UnitZ();
  }
  c.view = lookAt(c.eye, c.target, c.up);
  // The near plane is close enough for a camera just outside a 0.5 m robot; far covers the faded ground.
  c.projection = perspective(p.fov_deg * kDegToRad, aspect, 0.05, 200.0);
  return c;
}

Eigen::Matrix4d modelMatrix(const Primitive& prim) {
  Eigen::Affine3d m = Eigen::Affine3d::Identity();
  if (prim.shape == Primitive::Shape::Segment) {
    const Eigen::Vector3d a = vec(prim.a), b = vec(prim.b);
    const Eigen::Vector3d d = b - a;
    const double len = d.norm();
    const Eigen::Quaterniond r = len > 0 ? Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / len)
                                         : Eigen::Quaterniond::Identity();
    m.translate(0.5 * (a + b));
    m.rotate(r);
    m.scale(Eigen::Vector3d(prim.radius, prim.radius, 0.5 * len));
    return m.matrix();
  }
  const auto& q = prim.pose.q;
  m.translate(vec(prim.pose.p));
  m.rotate(Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized());
  if (prim.shape == Primitive::Shape::Cylinder) {
    m.scale(Eigen::Vector3d(prim.radius, prim.radius, prim.half_length));
  } else {
    m.scale(prim.radius);
  }
  return m.matrix();
}

Eigen::Vector4d boundingSphere(const Primitive& prim) {
  if (prim.shape == Primitive::Shape::Segment) {
    const Eigen::Vector3d a = vec(prim.a), b = vec(prim.b);
    const Eigen::Vector3d c = 0.5 * (a + b);
    return {c.x(), c.y(), c.z(), std::hypot(prim.radius, 0.5 * (b - a).norm())};
  }
  const double r = prim.shape == Primitive::Shape::Cylinder ? std::hypot(prim.radius, prim.half_length) : prim.radius;
  return {prim.pose.p[0], prim.pose.p[1], prim.pose.p[2], r};
}

}  // namespace gso::render
