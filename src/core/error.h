// Error tiers (CONTRIBUTING.md, habit 3):
//  - GSO_CHECK: an internal invariant; failing it is a bug, so it aborts with file and line.
//  - UserError: bad user input (scene file, flag, path); the message names file, field and value.
//    The program's edge catches it, prints it and exits with status 2.
//  - SimulationError: a run that diverged (NaN, explosion); names simulated time and the quantity.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace gso {

class UserError : public std::runtime_error {
 public:
  explicit UserError(const std::string& what) : std::runtime_error(what) {}
};

class SimulationError : public std::runtime_error {
 public:
  SimulationError(double time, const std::string& quantity, const std::string& what)
      : std::runtime_error(what), time_(time), quantity_(quantity) {}
  double time() const { return time_; }
  const std::string& quantity() const { return quantity_; }

 private:
  double time_;
  std::string quantity_;
};

[[noreturn]] inline void checkFailed(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "gso: internal error: %s (%s) at %s:%d\n", msg, expr, file, line);
  std::abort();
}

}  // namespace gso

#define GSO_CHECK(cond, msg) ((cond) ? static_cast<void>(0) : ::gso::checkFailed(#cond, __FILE__, __LINE__, msg))
