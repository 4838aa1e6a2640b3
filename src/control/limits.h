// The check that a parameter set in code lies within its scene key's range (control/params.h, limits).
#pragma once

#include "control/params.h"

namespace gso::control {

// Throws UserError "KEY = VALUE is not in [LO, HI]" when value is outside the closed range or not a number.
void requireWithin(double value, const Limit& limit);

}  // namespace gso::control
