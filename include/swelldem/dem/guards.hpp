// dem/guards.hpp — the stability guards: a run that goes wrong stops with its cause.
//
// Nothing may blow up silently: NaN or infinite states, runaway kinetic
// energy, an overlap beyond overlap_guard of the smaller radius, a packing
// thrown apart by its own growth, or the top plate leaving the packing stop
// the run with a GuardStop whose message names the step, the phase, the
// particle and the likely cause (load too high for the softened stiffness,
// time step too large, swelling too fast for the load). The guard and the
// cause are also given as values (guard(), cause()), so that a caller (and a
// test) can tell the stops apart without reading the text. The runs turn a
// GuardStop into complete = false and keep the curve so far.
#pragma once

#include <string>
#include <string_view>

#include "swelldem/dem/oedometer.hpp"
#include "swelldem/error.hpp"

namespace swelldem::dem {

// The guard that stopped a run.
enum class Guard {
  none,            // the run did not stop
  overlap,         // an overlap above overlap_guard of the smaller radius
  non_finite,      // a particle's position or velocity is NaN or infinite
  kinetic_energy,  // more kinetic energy than the loads can supply over the box height
  thrown_apart,    // the plate rose more than twice as fast as free swelling lifts it
  plate_left,      // the plate is far above the highest particle, or below the floor
  not_settled,     // the deposition or the loading found no equilibrium within settle_max_steps (the last)
};
// The likely cause a stop's message names.
enum class Cause {
  none,
  time_step,          // dt too large for the stiffness: lower dt_safety
  load,               // the load is too high for the softened stiffness
  swelling_rate,      // swelling too fast for the load (rate driver): raise steps or use quasi_static
  time_step_or_load,  // the plate left the packing: thrown apart (dt) or escaped under the load
  settling,           // too little damping or too small a step limit to reach equilibrium (the last)
};
std::string_view to_string(Guard guard);
std::string_view to_string(Cause cause);

// A stability guard fired; what() names the step, the particle and the likely cause.
class GuardStop : public NumericalError {
 public:
  GuardStop(Guard guard, Cause cause, const std::string& message)
      : NumericalError(message), guard_(guard), cause_(cause) {}
  Guard guard() const { return guard_; }
  Cause cause() const { return cause_; }

 private:
  Guard guard_;
  Cause cause_;
};

// The overlap guard is O(1) (the force loop tracks the largest overlap) and always checked;
// full = also NaN/inf, kinetic energy, the packing thrown apart and the plate position (O(N)).
void check_guards(Oedometer& o, bool full);

}  // namespace swelldem::dem
