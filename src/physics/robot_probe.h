// A robot's state set directly, as the tests, the calibrations and the benchmarks need it (a shell thrown at a
// speed, sliders displaced, a pose set). Never the program's: a run starts a robot only from its scene's initial
// conditions (RobotParams::initial). Kept out of Robot's interface so that no run can reach it; the include
// rules (tests/include_rules/check.sh) keep it out of every module but physics.
#pragma once

#include <array>
#include <vector>

#include "physics/robot.h"

namespace gso::physics {

class RobotProbe {
 public:
  explicit RobotProbe(Robot& robot) : robot_(robot) {}
  void setShellVelocity(const std::array<double, 3>& v, const std::array<double, 3>& omega);
  // Positions [m] and speeds [m/s] of the sliders as Observation::sliders counts them (shell minus mass).
  void setSliders(const std::vector<double>& q, const std::vector<double>& u);
  void setShellPosition(const std::array<double, 3>& p);
  void setShellOrientation(const std::array<double, 4>& quaternion);  // body to world (w, x, y, z)
  double stopPosition() const;                                        // [m] |q| at the joint stops

 private:
  Robot& robot_;
};

}  // namespace gso::physics
