// A state's particles renumbered (see particle_order.hpp).
#include "swelldem/dem/particle_order.hpp"

#include <algorithm>
#include <numeric>

#include "swelldem/error.hpp"

namespace swelldem::dem {
namespace {

// to[k] = from[order[k] * width + c] for c < width: `width` values per particle.
std::vector<double> permuted(const std::vector<double>& from, const std::vector<std::int32_t>& order,
                             std::size_t width) {
  std::vector<double> to(from.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t c = 0; c < width; ++c) to[k * width + c] = from[static_cast<std::size_t>(order[k]) * width + c];
  return to;
}

}  // namespace

std::vector<std::int32_t> height_order(const Particles& p) {
  std::vector<std::int32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    return p.y[static_cast<std::size_t>(a)] < p.y[static_cast<std::size_t>(b)];
  });
  return order;
}

EngineState reordered(const EngineState& state, const std::vector<std::int32_t>& order) {
  const std::size_t n = state.particles.size();
  std::vector<std::int32_t> index_of(n, -1);  // the new index of each old one
  if (order.size() != n) throw InputError("a particle order must name every particle once");
  for (std::size_t k = 0; k < n; ++k) {
    const auto old = static_cast<std::size_t>(order[k]);
    if (order[k] < 0 || old >= n || index_of[old] >= 0) throw InputError("a particle order must name every particle once");
    index_of[old] = static_cast<std::int32_t>(k);
  }
  EngineState out = state;
  const std::vector<const std::vector<double>*> from = state.particles.arrays();
  const std::vector<std::vector<double>*> to = out.particles.arrays();
  for (std::size_t a = 0; a < from.size(); ++a)
    if (from[a]->size() == n) *to[a] = permuted(*from[a], order, 1);
  const std::size_t width = state.particles.dimension == 3 ? 3 : 1;  // history values per contact
  for (std::size_t w = 0; w < out.wall_ft.size(); ++w)
    if (state.wall_ft[w].size() == width * n) out.wall_ft[w] = permuted(state.wall_ft[w], order, width);
  // The pairs renumbered, i < j again, then sorted by (i, j).
  const std::size_t pairs = state.pair_i.size();
  std::vector<std::size_t> by(pairs);
  std::vector<std::int32_t> i(pairs), j(pairs);
  std::vector<double> sign(pairs, 1.0);
  for (std::size_t c = 0; c < pairs; ++c) {
    i[c] = index_of[static_cast<std::size_t>(state.pair_i[c])];
    j[c] = index_of[static_cast<std::size_t>(state.pair_j[c])];
    if (i[c] > j[c]) {  // the tangential force on the new i is minus that on the old one: in 3D a vector
      std::swap(i[c], j[c]);  // (negated); in 2D its component along t = (-n_y, n_x), and n and t turn too
      sign[c] = width == 3 ? -1.0 : 1.0;
    }
  }
  std::iota(by.begin(), by.end(), std::size_t{0});
  std::sort(by.begin(), by.end(), [&](std::size_t a, std::size_t b) { return std::pair{i[a], j[a]} < std::pair{i[b], j[b]}; });
  for (std::size_t c = 0; c < pairs; ++c) {
    const std::size_t s = by[c];
    out.pair_i[c] = i[s];
    out.pair_j[c] = j[s];
    for (std::size_t v = 0; v < width; ++v) out.pair_ft[c * width + v] = sign[s] * state.pair_ft[s * width + v];
  }
  return out;
}

}  // namespace swelldem::dem
