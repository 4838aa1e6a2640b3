// The interface between a robot's sensorimotor loop and whatever closes it. A controller sees only
// numbers: n sensor values x and a scalar reward r, and emits m motor values y in [-1, 1]. It never
// includes physics, GL or OpenCV headers, so any robot with any n and m can use it unchanged.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/columns.h"
#include "core/error.h"

namespace gso::control {

class Controller {
 public:
  virtual ~Controller() = default;
  virtual int numSensors() const = 0;
  virtual int numMotors() const = 0;

  // One control step at simulated time t [s]: x holds numSensors() sensor values as the controller
  // sees them (after noise), r the reward observed since the last step. Writes numMotors() values to y.
  virtual void step(double t, const double* x, double r, double* y) = 0;

  // The internal state worth logging, as groups of trace columns with units and meanings, in a fixed order;
  // internals() writes their values in the same order.
  virtual std::vector<ColumnGroup> internalColumns() const { return {}; }
  virtual void internals(double* out) const { (void)out; }
  std::vector<std::string> internalNames() const { return columnNames(internalColumns()); }

  // What the controller remembers between steps, in core/state_io.h's form (empty for one that remembers nothing:
  // its motors a function of t and x), and its restoration: the steps after restore() are those after state() was
  // taken, to the bit. restore() throws UserError naming `what` for a state of another controller or shape.
  virtual std::string state() const { return {}; }
  virtual void restore(std::string_view bytes, const std::string& what) {
    if (!bytes.empty()) throw UserError(what + ": a controller state, but this controller keeps none");
  }
};

}  // namespace gso::control
