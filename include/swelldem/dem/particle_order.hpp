// dem/particle_order.hpp — an engine state with its particles put in the order of their heights.
//
// The engine's threads own contiguous runs of particle indices (engine_3d.hpp), and a pair whose
// two particles belong to two threads is computed twice and moves data between the cores. After
// a deposition the particles are only roughly in height order (they are poured from a lattice and
// mix as they fall), so the 3D cell's index runs overlap in height by a few grain layers and the
// borders between threads are crossed by several times the pairs that cross a horizontal plane.
// The preparation therefore puts a 3D deposit in height order before it is loaded: the same
// particles, the same contacts and histories, other indices. Nothing physical changes; the bits
// of what follows do (another order of the sums).
#pragma once

#include <cstdint>
#include <vector>

#include "swelldem/dem/engine.hpp"

namespace swelldem::dem {

// The indices of the particles from the lowest centre (y) to the highest; equal heights keep
// their order.
std::vector<std::int32_t> height_order(const Particles& p);

// The state with particle order[k] as particle k: every per-particle array, the wall contacts'
// histories, and the pairs' (i, j) renumbered, each pair again with i < j and the pairs sorted by
// (i, j). When i and j trade places a 3D history (the tangential force on i, a vector) is negated;
// a 2D one (its component along t = (-n_y, n_x), which turns with n) is not.
// `order` must be a permutation of the particles.
EngineState reordered(const EngineState& state, const std::vector<std::int32_t>& order);

}  // namespace swelldem::dem
