// A state renumbered by reordered() is the same physical state: a frictional 3D column (and a 2D
// one) with pair and wall histories, renumbered in reverse (every pair trades i and j) and in
// height order, gives each particle the same force and torque, and the same motion over steps,
// as the original; the height order sorts by y; a list that is not a permutation is refused.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "swelldem/dem/engine.hpp"
#include "swelldem/dem/particle_order.hpp"
#include "swelldem/error.hpp"

namespace {
using namespace swelldem::dem;

constexpr double kRho = 1300, kK0 = 4.29e8, kWidth = 6e-3;

EngineParams column_params(int dimension) {
  EngineParams q;
  q.mu = q.mu_wall = 0.5;
  q.restitution = 0.5;
  q.local_damping = 0.3;
  q.gy = -200 * 9.81;  // a strong gravity: the column settles within a few thousand steps
  q.walls = dimension == 3 ? Walls{false, false, true, kWidth, kK0, true} : Walls{true, true, true, kWidth, kK0, false};
  return q;
}

// Spheres dropped in a column and settled with friction: a state whose pairs and wall contacts
// carry histories.
EngineState settled_column(int dimension) {
  const double pitch = 0.7e-3, R = 0.5 * kWidth;
  Particles p;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> radius(0.3e-3, 0.34e-3), jitter(-0.02e-3, 0.02e-3);
  const int across = static_cast<int>(kWidth / pitch);
  for (int layer = 0; layer < 6; ++layer)
    for (int a = 0; a < across; ++a) {
      const double x = (a + 0.5) * pitch, y = (layer + 0.5) * pitch;
      if (dimension == 2) {
        p.add(x + jitter(rng), y + jitter(rng), radius(rng), kRho, kK0);
        continue;
      }
      for (int b = 0; b < across; ++b) {
        const double z = (b + 0.5) * pitch;
        if (std::hypot(x - R, z - R) < R - 0.5 * pitch)
          p.add(x + jitter(rng), y + jitter(rng), z + jitter(rng), radius(rng), kRho, kK0);
      }
    }
  Engine e(column_params(dimension), p);
  for (int i = 0; i < 4000; ++i) e.step();
  return e.state();
}

std::vector<std::vector<double> Particles::*> motion(int dimension) {
  if (dimension == 2) return {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy, &Particles::omega};
  return {&Particles::x,  &Particles::y,     &Particles::z,       &Particles::vx,
          &Particles::vy, &Particles::vz,    &Particles::omega,   &Particles::omega_x,
          &Particles::omega_y};
}
std::vector<std::vector<double> Particles::*> forces(int dimension) {
  if (dimension == 2) return {&Particles::fx, &Particles::fy, &Particles::torque};
  return {&Particles::fx, &Particles::fy, &Particles::fz, &Particles::torque, &Particles::torque_x, &Particles::torque_y};
}

// Each field of particle order[k] of `a` against particle k of `b`, within `relative` of the field's largest value.
void expect_same(const Particles& a, const Particles& b, const std::vector<std::int32_t>& order,
                 const std::vector<std::vector<double> Particles::*>& fields, double relative, const char* what) {
  for (auto field : fields) {
    const std::vector<double>& u = a.*field;
    const std::vector<double>& v = b.*field;
    double scale = 0;
    for (double value : u) scale = std::max(scale, std::abs(value));
    ASSERT_GT(scale, 0.0) << what;
    int differ = 0;
    for (std::size_t k = 0; k < order.size(); ++k)
      differ += !(std::abs(u[static_cast<std::size_t>(order[k])] - v[k]) <= relative * scale);
    EXPECT_EQ(differ, 0) << what << ": " << differ << " of " << order.size() << " particles";
  }
}

void expect_same_physics(int dimension, const std::vector<std::int32_t>& order, const EngineState& state) {
  const EngineState moved = reordered(state, order);
  Engine a(column_params(dimension), state), b(column_params(dimension), moved);
  a.evaluate_forces();
  b.evaluate_forces();
  EXPECT_EQ(a.stats().pair_contacts, b.stats().pair_contacts);
  EXPECT_EQ(a.stats().wall_contacts, b.stats().wall_contacts);
  expect_same(a.particles(), b.particles(), order, forces(dimension), 1e-12, "forces");
  for (int i = 0; i < 200; ++i) {
    a.step();
    b.step();
  }
  expect_same(a.particles(), b.particles(), order, motion(dimension), 1e-9, "after 200 steps");
}

TEST(DemParticleOrder, ReversedAndHeightOrderedStatesAreTheSameState) {
  for (int dimension : {3, 2}) {
    const EngineState state = settled_column(dimension);
    ASSERT_GT(state.pair_i.size(), state.particles.size() / 2) << dimension;  // pairs with a history
    std::size_t wall_histories = 0;
    for (const auto& h : state.wall_ft) wall_histories += std::count_if(h.begin(), h.end(), [](double f) { return f != 0; });
    ASSERT_GT(wall_histories, 10u) << dimension;
    std::vector<std::int32_t> reverse(state.particles.size());
    std::iota(reverse.rbegin(), reverse.rend(), 0);
    SCOPED_TRACE(dimension);
    expect_same_physics(dimension, reverse, state);
    expect_same_physics(dimension, height_order(state.particles), state);
  }
}

TEST(DemParticleOrder, HeightOrderSortsByHeightKeepingTies) {
  Particles p;
  for (double y : {3e-3, 1e-3, 2e-3, 1e-3, 0.5e-3}) p.add(1e-3, y, 1e-3, 0.2e-3, kRho, kK0);
  EXPECT_EQ(height_order(p), (std::vector<std::int32_t>{4, 1, 3, 2, 0}));
  const EngineState s = reordered(EngineState{p, {}, 0, 0, {}, {}, {}, {}}, height_order(p));
  EXPECT_TRUE(std::is_sorted(s.particles.y.begin(), s.particles.y.end()));
}

TEST(DemParticleOrder, AListThatIsNotAPermutationIsRefused) {
  Particles p;
  for (double y : {1e-3, 2e-3, 3e-3}) p.add(1e-3, y, 1e-3, 0.2e-3, kRho, kK0);
  const EngineState s{p, {}, 0, 0, {}, {}, {}, {}};
  EXPECT_THROW(reordered(s, {0, 1}), swelldem::InputError);
  EXPECT_THROW(reordered(s, {0, 1, 1}), swelldem::InputError);
  EXPECT_THROW(reordered(s, {0, 1, 3}), swelldem::InputError);
}

}  // namespace
