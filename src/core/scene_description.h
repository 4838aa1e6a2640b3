// A GL-free description of what to draw at one instant: the physics fills it, the renderer draws it.
// Neither side includes the other's headers (CONTRIBUTING.md, "Modules and who may include whom").
// World frame: z up, SI units.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace gso {

struct Pose {
  std::array<double, 3> p{0, 0, 0};     // position of the body origin in world [m]
  std::array<double, 4> q{1, 0, 0, 0};  // orientation as a unit quaternion (w, x, y, z), body to world
};

struct Primitive {
  enum class Shape { Sphere, Cylinder, Segment };
  Shape shape = Shape::Sphere;
  Pose pose;                         // for Cylinder the axis is the local z axis
  double radius = 0.1;               // [m]
  double half_length = 0.0;          // Cylinder: half length along local z [m]
  std::array<double, 3> a{0, 0, 0};  // Segment: end points in world [m]
  std::array<double, 3> b{0, 0, 0};
  std::array<float, 4> rgba{0.8f, 0.8f, 0.8f, 1.0f};
  std::string role;  // "shell", "mass", "axis", ... for styling and tests
};

struct SceneDescription {
  double time = 0.0;  // simulated time [s]
  std::vector<Primitive> primitives;
  std::array<double, 3> focus{0, 0, 0};  // the point a chase camera follows [m]
};

}  // namespace gso
