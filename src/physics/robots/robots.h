// The robots built into gso. Each lives in its own file here; robots.cpp lists them.
#pragma once

#include <utility>
#include <vector>

#include "physics/robot_definition.h"

namespace gso::physics {

using RobotDefiner = RobotDefinition (*)(const RobotParams&);

// The Sphere of the paper (sphere.cpp) and the Barrel (barrel.cpp).
RobotDefinition defineSphere(const RobotParams& params);
RobotDefinition defineBarrel(const RobotParams& params);

// Name and definer of every built-in robot, in the order `gso params` lists them.
const std::vector<std::pair<const char*, RobotDefiner>>& builtinRobots();

}  // namespace gso::physics
