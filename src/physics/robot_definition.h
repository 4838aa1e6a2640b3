// What a robot is, defined once: its shell, its masses and sliders, its sensors, how it may start, and how it
// looks. A RobotDefinition is plain data (no Simbody): Robot (robot.h) builds the multibody model from it, the
// scene module checks robot.type against the registered names, and videos and golden images draw the robot
// with describe() from a recorded pose without building the model.
//
// Adding a robot: one file in src/physics/robots/ with a function `RobotDefinition defineX(const RobotParams&)`
// and one line in src/physics/robots/robots.cpp (or, from a test or plugin, a call to registerRobot).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/scene_description.h"
#include "physics/params.h"

namespace gso::physics {

enum class ShellShape {
  Sphere,    // a ball of `radius`: touches the ground at its lowest point
  Cylinder,  // axis along body z, `radius` and `half_length`: touches the ground at the lowest rim points
};

// Row-major 3x3 rotation matrix, body to world.
using Rotation3 = std::array<double, 9>;

// At most this many sliders (motors) and sensors per robot: every fixed-size array of them is this long.
inline constexpr int kMaxSliders = 3;
inline constexpr int kMaxSensors = 3;
// |x_i| <= 1: each sensor is the world z-component of a unit body axis.
inline constexpr double kSensorBound = 1.0;

struct RobotDefinition {
  std::string type;  // the registered name
  ShellShape shape = ShellShape::Sphere;
  double radius = 0.5;       // [m]
  double half_length = 0.0;  // [m] Cylinder only
  double shell_mass = 0.3;   // [kg]
  // Principal moments of the shell per unit mass about its body axes [m^2] (Simbody's UnitInertia).
  std::array<double, 3> shell_unit_inertia{0, 0, 0};
  double mass = 1.0;          // [kg] each internal mass
  double mass_radius = 0.07;  // [m] each internal mass (inertia and drawing)
  // One slider per entry: the body axis (0 = x, 1 = y, 2 = z) its mass moves along. Motor i drives slider i.
  std::vector<int> slider_axes;
  double travel = 0.15;  // [m] the servo drives the slider coordinate to y * travel for motor value y in [-1, 1]
  // The way a positive motor moves each mass along its body axis: -1 for RobotParams::slider_sign ShellMinusMass
  // (the original's: the slider coordinate is shell minus mass), +1 for MassMinusShell.
  double motor_direction = -1.0;
  double stop = 0.195;  // [m] the joint stops at +-stop
  // Sensor i is the world z-component of body axis sensor_axes[i] (the paper's sensors).
  std::vector<int> sensor_axes;
  ServoParams servo;
  // The orientation at rest (InitialOrientation::Identity) and a random one drawn from the run's robot stream
  // (InitialOrientation::Random). The draw is part of the definition because each robot has its own symmetry.
  Rotation3 rest_orientation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::function<Rotation3(Rng&)> random_orientation;
  // Drawing: the shell's colour (RGBA, translucent) and the half length of each drawn slider rail [m].
  std::array<float, 4> shell_rgba{0.62f, 0.80f, 0.96f, 0.20f};
  double rail_half_length = 0.48;

  int numSliders() const { return static_cast<int>(slider_axes.size()); }
  int numSensors() const { return static_cast<int>(sensor_axes.size()); }
};

// The fields every robot derives the same way from its parameters: masses, travel y * range * diameter,
// stops at +-stop_factor * travel, servo, radius = diameter / 2, rails of 0.96 radius. A robot's definition
// starts from it and sets its shape, inertia, sliders, sensors and orientations.
RobotDefinition baseDefinition(const RobotParams& params);

using RobotFactory = std::function<RobotDefinition(const RobotParams&)>;

// Adds a robot type. Throws std::logic_error if the name is taken or empty.
void registerRobot(const std::string& type, RobotFactory factory);
// The registered names, built-in robots first.
std::vector<std::string> robotTypes();
// The definition of params.type with params applied. Throws UserError naming the key for an unknown type or
// inconsistent parameters (e.g. stops outside the shell).
RobotDefinition defineRobot(const RobotParams& params);

// The robot as drawable primitives at `body` with slider positions `sliders` [m] (numSliders() of them, each the
// shell's centre minus the mass along its body axis, as Observation::sliders and the trace count them): a rail and
// a mass per slider, then the translucent shell (drawn last).
SceneDescription describe(const RobotDefinition& robot, const Pose& body, const double* sliders, double time);

}  // namespace gso::physics
