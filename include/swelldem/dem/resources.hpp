// dem/resources.hpp — how much memory a scene's run needs, checked before anything is allocated.
//
// A typo such as n_particles = 100000000 must be refused at once with a number,
// not end in tens of seconds of allocation and std::bad_alloc or the kernel's
// OOM killer. estimate_memory() is a pure function of the Scene: it adds the
// particle arrays (state, the engine's copies, the growth hook's x = 0 values
// and the prepared packing's two stored states), the Verlet neighbour list (pairs bounded by the densest packing of
// the smallest spheres within the cut-off of the largest, and by n(n-1)/2),
// the recorded curve and one VTK snapshot's text. Each part is an upper
// estimate (vector capacity included), so a run needs at most about that much;
// check_memory() refuses a scene above kMemoryBound. Written down for a user in
// docs/limits.md.
#pragma once

#include "swelldem/dem/scene.hpp"

namespace swelldem::dem {

struct MemoryEstimate {
  double particles = 0;     // bytes: per-particle arrays of the state, the engine and the growth hook
  double neighbours = 0;    // bytes: the Verlet list with its per-pair history and scratch
  double curve = 0;         // bytes: recorded curve points and their CSV text
  double vtk_snapshot = 0;  // bytes: the text of one VTK snapshot (when snapshots are written)
  double pairs_per_particle = 0;
  double total() const { return particles + neighbours + curve + vtk_snapshot; }
};

// The largest estimate a run may have: 4 GiB (the scene of the paper needs about 0.75 MiB).
inline constexpr double kMemoryBound = 4.0 * 1024 * 1024 * 1024;

MemoryEstimate estimate_memory(const Scene& scene);

// Throws InputError naming n_particles (or curve_points) with the estimate and its parts when the
// estimate exceeds kMemoryBound. Expects a scene whose diameters are valid (validate() calls it last).
void check_memory(const Scene& scene);

}  // namespace swelldem::dem
