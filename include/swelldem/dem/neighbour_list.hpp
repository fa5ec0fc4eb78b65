// dem/neighbour_list.hpp — the Verlet list of particle pairs, and its indexes for the force loop.
//
// The engine's force loop looks at the pairs of this list only. It is built from a cell list
// (cell = largest diameter + skin): every pair i < j closer than r_i + r_j + skin, sorted by
// (i, j). It stays valid while every particle moved + grew less than skin/2 since the build (the
// engine's drift checks the displacement against the positions stored here, the growth hook the
// radii). Up to a few particles (EngineParams::all_pairs_max, e.g. the two-particle column) it holds
// every pair, built once and never searched again.
//
// Designed for the force loop (engine.cpp): a build also indexes the list by chunk of particles
// (the pairs (i, j) of each chunk, in blocks of kPairBlock), for the 2D layer's two passes by
// particle (which pair results act on each particle, in pair order), and lists the particles near
// each wall and the plate. The plate moves: the list also holds while the plate moved less than
// skin/2 since the build (the engine checks that at every evaluation, so also after a caller moved
// it). The tangential history of the pairs present in both the old and the new list is carried
// over (a merge of two sorted lists: deterministic). A plain aggregate: the engine reads its
// arrays in the hot loop.
// In the 3D cell the cells are cubes, the history is a vector (three values per pair, x y z in a
// row) and the particles near the cylinder take the place of those near the left wall.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "swelldem/dem/bodies.hpp"

namespace swelldem::dem {

// Blocks of the contact statistics: pairs and particles are summed per fixed block, the blocks in
// order, so no sum depends on how the blocks are shared out among threads.
inline constexpr std::size_t kPairBlock = 512, kParticleBlock = 512;
// The force loop's chunks of particles: pass 1 on a chunk's pairs (i, j), then pass 2 on its
// particles, while pass 1's results are still in cache (a multiple of kParticleBlock). Threads
// take whole chunks; the 3D cell's are one block, so that a few thousand spheres still make even
// shares (its force loop weighs its chunks by their work, engine_3d.hpp).
inline constexpr std::size_t kChunk = 4 * kParticleBlock, kChunk3 = kParticleBlock;
inline std::size_t blocks_of(std::size_t n, std::size_t block) { return (n + block - 1) / block; }

struct NeighbourList {
  // Pairs (pi, pj) with pi < pj, sorted; ft = tangential force history of each pair (N): one value
  // per pair in 2D, three (x, y, z) in 3D.
  std::vector<std::int32_t> pi, pj;
  std::vector<double> ft;
  // By particle (2D only): particle i's entries are incidence[incidence_start[i] .. incidence_start[i+1]):
  // 2 c for a pair (i, j), 2 c + 1 for a pair (h, i), in increasing c.
  std::vector<std::int32_t> incidence_start, incidence;
  std::size_t chunk = kChunk;                // particles per chunk (kChunk; the 3D cell's engine sets kChunk3)
  std::vector<std::size_t> chunk_pairs;      // the first pair of each chunk of particles, and np
  std::vector<std::size_t> chunk_blocks;     // the first pair block of each chunk, and the number of pair blocks
  std::vector<std::size_t> block_low_chunk;  // per particle block (2D): the earliest chunk holding one of its pairs
  // The particles near the planes (left, right and bottom walls and the plate, bodies.hpp; in 3D
  // the cylinder, none, the floor and the plate) at the last build, in index order.
  std::array<std::vector<std::int32_t>, 4> wall_near;
  Plate plate_at_build;  // the plate (active, y) the plate's list was made for
  // State at the last build: positions and radii; the largest radius growth since then.
  std::vector<double> xb, yb, zb, rb;  // zb: 3D only
  double max_growth = 0.0;
  bool need_build = true;  // set by the drift when a particle moved too far
  bool all_pairs = false;  // few particles (<= all_pairs_max): the list holds every pair
  long builds = 0;

  std::size_t size() const { return pi.size(); }
  // Rebuilds the list for particles p (kept as it is while a particle is not finite: the guards
  // report that). skin in m.
  void build(const Particles& p, const Walls& walls, const Plate& plate, double skin, std::size_t all_pairs_max);
  // True when the plate was placed or moved (by skin/2 or more) since the build: the list must be
  // built again for it.
  bool plate_moved(const Plate& plate, double skin) const;

 private:
  std::pair<std::vector<std::int32_t>, std::vector<std::int32_t>> search(const Particles& p, double skin);
  std::pair<std::vector<std::int32_t>, std::vector<std::int32_t>> search_3d(const Particles& p, double skin);
  void adopt(const Particles& p, const Walls& walls, const Plate& plate, double skin,
             std::vector<std::int32_t> new_i, std::vector<std::int32_t> new_j);
  void index_pairs(std::size_t n, bool by_particle);
  void index_by_particle(std::size_t n);
  void index_walls(const Particles& p, const Walls& walls, const Plate& plate, double skin);
  // Scratch for the cell list.
  std::vector<std::int32_t> cell_start_, cell_items_;
};

}  // namespace swelldem::dem
