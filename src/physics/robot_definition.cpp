#include "physics/robot_definition.h"

#include <Eigen/Geometry>
#include <array>

#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/error.h"
#include "physics/robots/robots.h"

namespace gso::physics {

namespace {

struct Registry {
  std::mutex mu;
  std::vector<std::pair<std::string, RobotFactory>> entries;
  Registry() {
    for (const auto& [name, factory] : builtinRobots()) entries.emplace_back(name, factory);
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

void requirePositive(double v, const char* key) {
  if (!(v > 0)) {
    std::ostringstream s;
    s << "parameter '" << key << "' must be positive, got " << v;
    throw UserError(s.str());
  }
}

constexpr double kRailRadius = 0.009;  // [m] drawn thickness of a slider rail
const std::array<float, 4> kRailColor{0.22f, 0.23f, 0.26f, 1.0f};
const std::array<std::array<float, 4>, 3> kMassColors{
    {{0.86f, 0.22f, 0.16f, 1.0f}, {0.22f, 0.68f, 0.26f, 1.0f}, {0.20f, 0.36f, 0.88f, 1.0f}}};

std::array<double, 3> arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

RobotDefinition baseDefinition(const RobotParams& p) {
  requirePositive(p.diameter, "robot.diameter");
  requirePositive(p.shell_mass, "robot.shell_mass");
  requirePositive(p.mass, "robot.mass");
  RobotDefinition d;
  d.type = p.type;
  d.radius = p.diameter / 2;
  d.shell_mass = p.shell_mass;
  d.mass = p.mass;
  d.mass_radius = p.mass_radius;
  d.travel = p.range * p.diameter;
  d.stop = p.stop_factor * d.travel;
  d.motor_direction = p.slider_sign == SliderSign::ShellMinusMass ? -1.0 : 1.0;
  d.servo = p.servo;
  d.rail_half_length = 0.96 * d.radius;
  return d;
}

void registerRobot(const std::string& type, RobotFactory factory) {
  if (type.empty() || !factory) throw std::logic_error("registerRobot: empty name or factory");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  for (const auto& e : r.entries) {
    if (e.first == type) throw std::logic_error("registerRobot: robot '" + type + "' is registered already");
  }
  r.entries.emplace_back(type, std::move(factory));
}

std::vector<std::string> robotTypes() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  std::vector<std::string> names;
  for (const auto& e : r.entries) names.push_back(e.first);
  return names;
}

RobotDefinition defineRobot(const RobotParams& params) {
  RobotFactory factory;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mu);
    for (const auto& e : r.entries) {
      if (e.first == params.type) factory = e.second;
    }
  }
  if (!factory) {
    std::string names;
    for (const auto& n : robotTypes()) names += (names.empty() ? "" : ", ") + n;
    throw UserError("robot.type = '" + params.type + "' is not a registered robot (" + names + ")");
  }
  RobotDefinition d = factory(params);
  if (d.stop >= d.radius) {
    throw UserError("robot.range x robot.stop_factor puts the stops outside the shell (" + std::to_string(d.stop) +
                    " m >= radius " + std::to_string(d.radius) + " m)");
  }
  if (d.slider_axes.empty() || d.numSliders() > kMaxSliders || d.sensor_axes.empty() || d.numSensors() > kMaxSensors) {
    throw std::logic_error("robot '" + d.type + "': needs 1 to " + std::to_string(kMaxSliders) + " sliders and 1 to " +
                           std::to_string(kMaxSensors) + " sensors");
  }
  for (int a : d.slider_axes) {
    if (a < 0 || a > 2) throw std::logic_error("robot '" + d.type + "': slider axis out of 0..2");
  }
  // What the step assumes of the topology (robot.cpp): a free shell with its centre of mass at its centre, and
  // sliders through that centre along distinct body axes, so the sliders are orthogonal and a mass on its slider
  // keeps its speed along it under an impulse on the shell (the closed-form response, addShellResponse).
  for (size_t i = 0; i < d.slider_axes.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (d.slider_axes[i] == d.slider_axes[j]) {
        throw std::logic_error("robot '" + d.type + "': two sliders on body axis " + std::to_string(d.slider_axes[i]) +
                               " (the step assumes orthogonal sliders)");
      }
    }
  }
  const std::array<double, 3>& I = d.shell_unit_inertia;
  if (!(I[0] > 0 && I[1] > 0 && I[2] > 0) || I[0] > I[1] + I[2] || I[1] > I[0] + I[2] || I[2] > I[0] + I[1]) {
    throw std::logic_error("robot '" + d.type + "': the shell's principal moments are not those of a body");
  }
  if (!(d.radius > 0) || !(d.shell_mass > 0) || !(d.mass > 0) || d.half_length < 0 ||
      (d.shape == ShellShape::Cylinder) != (d.half_length > 0)) {
    throw std::logic_error("robot '" + d.type + "': a shell without size or mass, or a cylinder without length");
  }
  for (int a : d.sensor_axes) {
    if (a < 0 || a > 2) throw std::logic_error("robot '" + d.type + "': sensor axis out of 0..2");
  }
  if (!d.random_orientation) throw std::logic_error("robot '" + d.type + "': no random orientation");
  return d;
}

SceneDescription describe(const RobotDefinition& robot, const Pose& body, const double* sliders, double time) {
  SceneDescription s;
  s.time = time;
  s.focus = body.p;
  const Eigen::Quaterniond q = Eigen::Quaterniond(body.q[0], body.q[1], body.q[2], body.q[3]).normalized();
  const Eigen::Vector3d c(body.p[0], body.p[1], body.p[2]);
  for (int i = 0; i < robot.numSliders(); ++i) {
    const Eigen::Vector3d a = q * Eigen::Vector3d::Unit(robot.slider_axes[i]);
    Primitive rail;
    rail.shape = Primitive::Shape::Segment;
    rail.a = arr(c - robot.rail_half_length * a);
    rail.b = arr(c + robot.rail_half_length * a);
    rail.radius = kRailRadius;
    rail.rgba = kRailColor;
    rail.role = "axis";
    s.primitives.push_back(rail);
    Primitive mass;
    mass.shape = Primitive::Shape::Sphere;
    mass.pose.p = arr(c - sliders[i] * a);  // sliders[i] = (c - mass) . a
    mass.pose.q = body.q;
    mass.radius = robot.mass_radius;
    mass.rgba = kMassColors[static_cast<size_t>(i) % kMassColors.size()];
    mass.role = "mass";
    s.primitives.push_back(mass);
  }
  Primitive shell;
  shell.shape = robot.shape == ShellShape::Cylinder ? Primitive::Shape::Cylinder : Primitive::Shape::Sphere;
  shell.pose = body;
  shell.radius = robot.radius;
  shell.half_length = robot.shape == ShellShape::Cylinder ? robot.half_length : 0.0;
  shell.rgba = robot.shell_rgba;
  shell.role = "shell";
  s.primitives.push_back(shell);
  return s;
}

}  // namespace gso::physics
