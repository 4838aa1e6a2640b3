#include "physics/robots/robots.h"

namespace gso::physics {

// Each robot's file defines its definer.
RobotDefinition defineSphere(const RobotParams& params);  // sphere.cpp: the paper's Sphere
RobotDefinition defineBarrel(const RobotParams& params);  // barrel.cpp: the paper's Barrel

const std::vector<std::pair<const char*, RobotDefiner>>& builtinRobots() {
  static const std::vector<std::pair<const char*, RobotDefiner>> robots{
      {"sphere", &defineSphere},
      {"barrel", &defineBarrel},
  };
  return robots;
}

}  // namespace gso::physics
