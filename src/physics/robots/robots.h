// The robots built into gso. Each lives in its own file here (sphere.cpp, barrel.cpp) and has one line in
// robots.cpp.
#pragma once

#include <utility>
#include <vector>

#include "physics/robot_definition.h"

namespace gso::physics {

using RobotDefiner = RobotDefinition (*)(const RobotParams&);

// Name and definer of every built-in robot, in the order `gso params` lists them.
const std::vector<std::pair<const char*, RobotDefiner>>& builtinRobots();

}  // namespace gso::physics
