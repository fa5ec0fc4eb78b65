// dem/preparation.hpp — a loaded packing, made once and swelled many times.
//
// prepare() goes through the paper's preparation: a random non-overlapping
// cloud (a jittered lattice from the scene's seed), deposition under gravity,
// the plate placed on the highest particle, the force ramped to F, and
// equilibrium under F, whose plate height is h0. The result is a Packing: a
// value holding the scene it was made for, the engine state after the
// deposition and the state at equilibrium under F. swell() (simulation.hpp)
// starts every swelling run from such a value, so a packing read from a file
// (packing_file.hpp) gives the same bits as the run that prepared it.
//
// What the preparation does not need, it skips. The deposition only has to
// make a random packing: it runs under deposition_gravity times the gravity
// (16 by default), which settles it 4 times sooner in simulated time, while
// the self-weight overlaps stay far below those of any plate force (the
// seed-mean curve is unchanged; docs/benchmarks.md). The loading ramps the
// gravity back down while it ramps the force to F, and ramps the stiffness
// geometrically from deposition_stiffness (0 = k0) to k0 and k_wall. So the
// deposited state does not depend on k0, F or the friction: a packing whose
// scene differs from a new scene only in those (loading keys, see KeyStage) is
// loaded again from its deposited state, at the cost of the loading alone,
// with exactly the result of a fresh preparation whose deposition_stiffness is
// the stiffness the packing was deposited at (a scene that leaves
// deposition_stiffness at 0 takes the packing's). A packing whose deposition
// keys differ is refused with the keys named.
#pragma once

#include <string>

#include "swelldem/dem/engine.hpp"
#include "swelldem/dem/oedometer.hpp"
#include "swelldem/dem/scene.hpp"

namespace swelldem::dem {

struct Packing {
  Scene scene;               // the scene it was prepared for (deposition_stiffness: the value used, never 0)
  std::string source;        // the file it was read from ("" when made in memory), for messages
  EngineState deposited;     // after the deposition: no plate, every body at scene.deposition_stiffness
  EngineState loaded;        // at equilibrium under scene.force, every particle at k0
  double cloud_height = 0;   // m, top of the initial cloud
  double h0 = 0;             // m, plate height in `loaded`
  long deposition_steps = 0, loading_steps = 0;
};

// The whole preparation. Throws InputError for an invalid scene, GuardStop when a phase fails.
Packing prepare(const Scene& scene, const Progress& progress = {});

// A packing that fits `scene`: the stored one when no deposition or loading key differs (its
// scene's swelling keys replaced by the scene's); the loading phase again from the stored deposit
// when only loading keys (k0, k_wall, F, friction, plate mass, load ramp, settle tolerance) differ.
// Refuses (InputError) a packing whose deposition keys differ, naming each key and both values.
Packing packing_for(const Packing& stored, const Scene& scene, const Progress& progress = {});

}  // namespace swelldem::dem
