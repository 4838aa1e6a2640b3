#include "control/limits.h"

#include <sstream>

#include "core/error.h"

namespace gso::control {

void requireWithin(double value, const Limit& limit) {
  if (value >= limit.lo && value <= limit.hi) return;
  std::ostringstream what;
  what << limit.key << " = " << value << " is not in [" << limit.lo << ", " << limit.hi << "]";
  throw UserError(what.str());
}

}  // namespace gso::control
