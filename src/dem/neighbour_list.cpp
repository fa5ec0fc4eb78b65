// The Verlet list and its indexes (see neighbour_list.hpp).
#include "swelldem/dem/neighbour_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace swelldem::dem {

void NeighbourList::build(const Particles& p, const Walls& walls, const Plate& plate, double skin,
                          std::size_t all_pairs_max) {
  const std::size_t n = p.size();
  need_build = false;
  if (n <= all_pairs_max) {  // e.g. the two-particle column: all pairs, built once, never searched again
    all_pairs = true;
    std::vector<std::int32_t> all_i, all_j;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        all_i.push_back(static_cast<std::int32_t>(i));
        all_j.push_back(static_cast<std::int32_t>(j));
      }
    adopt(p, walls, plate, skin, std::move(all_i), std::move(all_j));
    return;
  }
  if (first_non_finite(p) >= 0) {  // the guards report it; keep the old list
    if (chunk_pairs.empty()) index_pairs(n, p.dimension == 2);
    return;
  }
  auto [new_i, new_j] = p.dimension == 3 ? search_3d(p, skin) : search(p, skin);
  adopt(p, walls, plate, skin, std::move(new_i), std::move(new_j));
}

bool NeighbourList::plate_moved(const Plate& plate, double skin) const {
  if (all_pairs || !plate.active) return false;  // every particle is near; no plate to touch
  return !plate_at_build.active || !(std::abs(plate.y - plate_at_build.y) < 0.5 * skin);
}

// Cell list (cell = largest diameter + skin) -> the pairs i < j closer than r_i + r_j + skin,
// sorted by (i, j).
std::pair<std::vector<std::int32_t>, std::vector<std::int32_t>> NeighbourList::search(const Particles& p,
                                                                                       double skin) {
  const std::size_t n = p.size();
  double xmin = p.x[0], xmax = xmin, ymin = p.y[0], ymax = ymin, r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, p.x[i]);
    xmax = std::max(xmax, p.x[i]);
    ymin = std::min(ymin, p.y[i]);
    ymax = std::max(ymax, p.y[i]);
    r_max = std::max(r_max, p.r[i]);
  }
  double cell = 2.0 * r_max + skin;
  // A particle thrown far away must not make the grid huge: at most ~4 cells per particle.
  while (((xmax - xmin) / cell + 1) * ((ymax - ymin) / cell + 1) > 4.0 * static_cast<double>(n) + 16.0) cell *= 2.0;
  const long ncx = static_cast<long>((xmax - xmin) / cell) + 1, ncy = static_cast<long>((ymax - ymin) / cell) + 1;
  std::vector<std::int32_t> cell_of(n);
  cell_start_.assign(static_cast<std::size_t>(ncx * ncy + 1), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = std::min(ncx - 1, static_cast<long>((p.x[i] - xmin) / cell));
    const long cy = std::min(ncy - 1, static_cast<long>((p.y[i] - ymin) / cell));
    cell_of[i] = static_cast<std::int32_t>(cy * ncx + cx);
    ++cell_start_[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.assign(n, 0);
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] =
        static_cast<std::int32_t>(i);
  }
  std::vector<std::int32_t> new_i, new_j, cand;
  new_i.reserve(pi.size() + n);
  new_j.reserve(pj.size() + n);
  for (std::size_t i = 0; i < n; ++i) {
    const long c = cell_of[i], cx = c % ncx, cy = c / ncx;
    cand.clear();
    for (long yy = std::max(0L, cy - 1); yy <= std::min(ncy - 1, cy + 1); ++yy)
      for (long xx = std::max(0L, cx - 1); xx <= std::min(ncx - 1, cx + 1); ++xx) {
        const std::size_t cc = static_cast<std::size_t>(yy * ncx + xx);
        for (std::int32_t q = cell_start_[cc]; q < cell_start_[cc + 1]; ++q) {
          const std::int32_t j = cell_items_[static_cast<std::size_t>(q)];
          if (j <= static_cast<std::int32_t>(i)) continue;
          const double dx = p.x[static_cast<std::size_t>(j)] - p.x[i], dy = p.y[static_cast<std::size_t>(j)] - p.y[i];
          const double cut = p.r[i] + p.r[static_cast<std::size_t>(j)] + skin;
          if (dx * dx + dy * dy < cut * cut) cand.push_back(j);
        }
      }
    std::sort(cand.begin(), cand.end());
    for (const std::int32_t j : cand) {
      new_i.push_back(static_cast<std::int32_t>(i));
      new_j.push_back(j);
    }
  }
  return {std::move(new_i), std::move(new_j)};
}

// The same with cubic cells (the 3D cell).
std::pair<std::vector<std::int32_t>, std::vector<std::int32_t>> NeighbourList::search_3d(const Particles& p,
                                                                                          double skin) {
  const std::size_t n = p.size();
  std::array<double, 3> lo{p.x[0], p.y[0], p.z[0]}, hi = lo;
  double r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::array<double, 3> c{p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
    r_max = std::max(r_max, p.r[i]);
  }
  double cell = 2.0 * r_max + skin;
  auto cells = [&](int a) { return static_cast<long>((hi[a] - lo[a]) / cell) + 1; };
  // A particle thrown far away must not make the grid huge: at most ~4 cells per particle.
  while (static_cast<double>(cells(0)) * static_cast<double>(cells(1)) * static_cast<double>(cells(2)) >
         4.0 * static_cast<double>(n) + 64.0)
    cell *= 2.0;
  const std::array<long, 3> nc{cells(0), cells(1), cells(2)};
  auto cell_index = [&](std::size_t i) {
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    long at[3];
    for (int a = 0; a < 3; ++a) at[a] = std::min(nc[a] - 1, static_cast<long>((c[a] - lo[a]) / cell));
    return std::array<long, 3>{at[0], at[1], at[2]};
  };
  auto flat = [&](long cx, long cy, long cz) { return static_cast<std::size_t>((cz * nc[1] + cy) * nc[0] + cx); };
  cell_start_.assign(static_cast<std::size_t>(nc[0] * nc[1] * nc[2] + 1), 0);
  std::vector<std::int32_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = cell_index(i);
    cell_of[i] = static_cast<std::int32_t>(flat(c[0], c[1], c[2]));
    ++cell_start_[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.assign(n, 0);
  std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    cell_items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] = static_cast<std::int32_t>(i);
  std::vector<std::int32_t> new_i, new_j, cand;
  new_i.reserve(pi.size() + n);
  new_j.reserve(pj.size() + n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = cell_index(i);
    cand.clear();
    for (long zz = std::max(0L, c[2] - 1); zz <= std::min(nc[2] - 1, c[2] + 1); ++zz)
      for (long yy = std::max(0L, c[1] - 1); yy <= std::min(nc[1] - 1, c[1] + 1); ++yy)
        for (long xx = std::max(0L, c[0] - 1); xx <= std::min(nc[0] - 1, c[0] + 1); ++xx) {
          const std::size_t cc = flat(xx, yy, zz);
          for (std::int32_t q = cell_start_[cc]; q < cell_start_[cc + 1]; ++q) {
            const auto j = static_cast<std::size_t>(cell_items_[static_cast<std::size_t>(q)]);
            if (j <= i) continue;
            const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
            const double cut = p.r[i] + p.r[j] + skin;
            if (dx * dx + dy * dy + dz * dz < cut * cut) cand.push_back(static_cast<std::int32_t>(j));
          }
        }
    std::sort(cand.begin(), cand.end());
    for (const std::int32_t j : cand) {
      new_i.push_back(static_cast<std::int32_t>(i));
      new_j.push_back(j);
    }
  }
  return {std::move(new_i), std::move(new_j)};
}

// The new list replaces the old; the tangential history of pairs present in both is carried over
// (merge of two sorted lists: deterministic).
void NeighbourList::adopt(const Particles& p, const Walls& walls, const Plate& plate, double skin,
                          std::vector<std::int32_t> new_i,
                          std::vector<std::int32_t> new_j) {
  const std::size_t width = p.dimension == 3 ? 3 : 1;  // history values per pair
  std::vector<double> new_ft(width * new_i.size(), 0.0);
  for (std::size_t a = 0, b = 0; a < new_i.size() && b < pi.size();) {
    if (pi[b] < new_i[a] || (pi[b] == new_i[a] && pj[b] < new_j[a])) {
      ++b;
    } else if (pi[b] == new_i[a] && pj[b] == new_j[a]) {
      for (std::size_t k = 0; k < width; ++k) new_ft[width * a + k] = ft[width * b + k];
      ++a;
      ++b;
    } else {
      ++a;
    }
  }
  pi = std::move(new_i);
  pj = std::move(new_j);
  ft = std::move(new_ft);
  index_pairs(p.size(), p.dimension == 2);
  index_walls(p, walls, plate, skin);
  xb = p.x;
  yb = p.y;
  zb = p.z;
  rb = p.r;
  max_growth = 0.0;
  ++builds;
}

// The list by chunk; with by_particle (the 2D layer's two passes) also by particle: where pass 2
// finds each particle's side of its pairs (the pairs (h, i), h < i, come before the pairs (i, j)).
// The 3D cell's force loop adds each pair to its particles at once and reads no such index.
void NeighbourList::index_pairs(std::size_t n, bool by_particle) {
  const std::size_t np = pi.size();
  chunk_pairs.assign(blocks_of(n, chunk) + 1, 0);
  for (std::size_t c = 0; c < np; ++c) ++chunk_pairs[static_cast<std::size_t>(pi[c]) / chunk + 1];
  for (std::size_t k = 1; k < chunk_pairs.size(); ++k) chunk_pairs[k] += chunk_pairs[k - 1];
  chunk_blocks.assign(chunk_pairs.size(), 0);
  for (std::size_t k = 1; k < chunk_blocks.size(); ++k)
    chunk_blocks[k] = chunk_blocks[k - 1] + blocks_of(chunk_pairs[k] - chunk_pairs[k - 1], kPairBlock);
  if (by_particle) index_by_particle(n);
}

void NeighbourList::index_by_particle(std::size_t n) {
  const std::size_t np = pi.size();
  incidence_start.assign(n + 1, 0);
  for (std::size_t c = 0; c < np; ++c) {
    ++incidence_start[static_cast<std::size_t>(pi[c]) + 1];
    ++incidence_start[static_cast<std::size_t>(pj[c]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) incidence_start[i + 1] += incidence_start[i];
  incidence.resize(2 * np);
  std::vector<std::int32_t> fill(incidence_start.begin(), incidence_start.end() - 1);
  for (std::size_t c = 0; c < np; ++c) {  // c increasing: each particle's entries in pair order
    incidence[static_cast<std::size_t>(fill[static_cast<std::size_t>(pi[c])]++)] = static_cast<std::int32_t>(2 * c);
    incidence[static_cast<std::size_t>(fill[static_cast<std::size_t>(pj[c])]++)] = static_cast<std::int32_t>(2 * c + 1);
  }
  // The earliest chunk whose pass 1 a particle block's pass 2 reads: that of the smallest pi among
  // its particles' pairs (pairs are sorted by pi, so the first entry of each particle is its smallest).
  block_low_chunk.assign(blocks_of(n, kParticleBlock), 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t low = i / chunk;
    if (incidence_start[i] < incidence_start[i + 1])
      low = std::min(low, static_cast<std::size_t>(pi[static_cast<std::size_t>(incidence[static_cast<std::size_t>(incidence_start[i])] >> 1)]) / chunk);
    std::size_t& b = block_low_chunk[i / kParticleBlock];
    b = i % kParticleBlock == 0 ? low : std::min(b, low);
  }
}

// The particles that may touch the left, right and bottom walls and the plate before the next
// build: those within a skin of them now (until then every particle moves and grows by less than
// skin/2, and the plate moves less than skin/2). With every pair listed (a few particles, never
// searched again), every particle.
void NeighbourList::index_walls(const Particles& p, const Walls& W, const Plate& plate, double skin) {
  const double reach = all_pairs ? std::numeric_limits<double>::infinity() : skin;
  const std::array<Plane, 4> bodies = planes(W, plate);
  plate_at_build = plate;
  for (std::size_t w = 0; w < wall_near.size(); ++w) {
    const Plane& pl = bodies[w];
    const double* c = pl.axis == 0 ? p.x.data() : p.y.data();
    const double offset = pl.offset;
    std::vector<std::int32_t>& near = wall_near[w];
    near.clear();
    if (!pl.present) continue;
    // gap = distance to the plane (offset - sign c) - r
    if (pl.sign > 0) {
      for (std::size_t i = 0; i < p.size(); ++i)
        if ((offset - c[i]) - p.r[i] < reach) near.push_back(static_cast<std::int32_t>(i));
    } else {
      for (std::size_t i = 0; i < p.size(); ++i)
        if ((offset + c[i]) - p.r[i] < reach) near.push_back(static_cast<std::int32_t>(i));
    }
  }
  if (W.cylinder) {  // gap = R - rho - r, rho the distance to the axis
    const double R = 0.5 * W.width;
    std::vector<std::int32_t>& near = wall_near[0];
    for (std::size_t i = 0; i < p.size(); ++i)
      if (R - std::hypot(p.x[i] - R, p.z[i] - R) - p.r[i] < reach) near.push_back(static_cast<std::int32_t>(i));
  }
}

}  // namespace swelldem::dem
