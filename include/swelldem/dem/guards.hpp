// dem/guards.hpp — the stability guards: a run that goes wrong stops with its cause.
//
// Nothing may blow up silently: NaN or infinite states, runaway kinetic
// energy, an overlap beyond overlap_guard of the smaller radius, a packing
// thrown apart by its own growth, or the top plate leaving the packing stop
// the run with a GuardStop whose message names the step, the phase, the
// particle and the likely cause (load too high for the softened stiffness,
// time step too large, swelling too fast for the load). The runs turn a
// GuardStop into complete = false and keep the curve so far.
#pragma once

#include "swelldem/dem/oedometer.hpp"
#include "swelldem/error.hpp"

namespace swelldem::dem {

// A stability guard fired; what() names the step, the particle and the likely cause.
class GuardStop : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

// The overlap guard is O(1) (the force loop tracks the largest overlap) and always checked;
// full = also NaN/inf, kinetic energy, the packing thrown apart and the plate position (O(N)).
void check_guards(Oedometer& o, bool full);

}  // namespace swelldem::dem
