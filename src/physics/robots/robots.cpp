#include "physics/robots/robots.h"

namespace gso::physics {

const std::vector<std::pair<const char*, RobotDefiner>>& builtinRobots() {
  static const std::vector<std::pair<const char*, RobotDefiner>> robots{
      {"sphere", &defineSphere},
      {"barrel", &defineBarrel},
  };
  return robots;
}

}  // namespace gso::physics
