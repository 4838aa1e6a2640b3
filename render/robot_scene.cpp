#include "render/robot_scene.h"

#include <Eigen/Geometry>
#include <array>

namespace gso::render {
namespace {

constexpr double kAxisRadius = 0.009;  // [m] drawn thickness of a slider rail
const std::array<float, 4> kAxisColor{0.22f, 0.23f, 0.26f, 1.0f};
const std::array<std::array<float, 4>, 3> kMassColors{
    {{0.86f, 0.22f, 0.16f, 1.0f}, {0.22f, 0.68f, 0.26f, 1.0f}, {0.20f, 0.36f, 0.88f, 1.0f}}};

std::array<double, 3> arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

SceneDescription robotScene(const RobotGeometry& g, const Pose& body, const double* sliders, double time) {
  SceneDescription s;
  s.time = time;
  s.focus = body.p;
  const Eigen::Quaterniond q = Eigen::Quaterniond(body.q[0], body.q[1], body.q[2], body.q[3]).normalized();
  const Eigen::Vector3d c(body.p[0], body.p[1], body.p[2]);
  for (int i = 0; i < g.sliders && i < 3; ++i) {
    const Eigen::Vector3d a = q * Eigen::Vector3d::Unit(i);
    Primitive rail;
    rail.shape = Primitive::Shape::Segment;
    rail.a = arr(c - g.rail_half * a);
    rail.b = arr(c + g.rail_half * a);
    rail.radius = kAxisRadius;
    rail.rgba = kAxisColor;
    rail.role = "axis";
    s.primitives.push_back(rail);
    Primitive mass;
    mass.shape = Primitive::Shape::Sphere;
    mass.pose.p = arr(c + sliders[i] * a);
    mass.pose.q = body.q;
    mass.radius = g.mass_radius;
    mass.rgba = kMassColors[i];
    mass.role = "mass";
    s.primitives.push_back(mass);
  }
  Primitive shell;
  shell.shape = g.barrel ? Primitive::Shape::Cylinder : Primitive::Shape::Sphere;
  shell.pose = body;
  shell.radius = g.radius;
  shell.half_length = g.barrel ? g.half_length : 0.0;
  shell.rgba = g.barrel ? std::array<float, 4>{0.96f, 0.82f, 0.55f, 0.22f} : std::array<float, 4>{0.62f, 0.80f, 0.96f, 0.20f};
  shell.role = "shell";
  s.primitives.push_back(shell);
  return s;
}

}  // namespace gso::render
