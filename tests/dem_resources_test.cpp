// Tests for include/swelldem/dem/resources.hpp: the memory estimate of a scene against its closed form
// and against a real packing's neighbour list, and the refusal of scenes above the bound before any
// allocation (validate() calls it).
#include "swelldem/dem/resources.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "swelldem/dem/oedometer.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/error.hpp"

namespace swelldem::dem {
namespace {

TEST(DemResources, PairsFollowTheDensestPackingBound) {
  Scene s;
  s.n_particles = 1000;
  s.d_min = s.d_max = 1e-3;
  s.skin = 0.2;
  const auto e = estimate_memory(s);
  // Centres within d (1 + skin) of a sphere; spheres of radius d/2 in the disk of radius d (1 + skin) + d/2,
  // at most at the hexagonal packing fraction pi / (2 sqrt 3); each pair counted once.
  const double reach = 1e-3 * 1.2 + 0.5e-3, r = 0.5e-3;
  const double hexagonal = 3.14159265358979 / (2.0 * std::sqrt(3.0));
  EXPECT_NEAR(e.pairs_per_particle, 0.5 * hexagonal * reach * reach / (r * r), 1e-3);
  // A few spheres: every pair, n (n - 1) / 2.
  s.n_particles = 3;
  EXPECT_DOUBLE_EQ(estimate_memory(s).pairs_per_particle, 1.0);
}

TEST(DemResources, TheCellsPairsFollowTheClosePackingBound) {
  Scene s;
  s.dimension = 3;
  s.n_particles = 1000;
  s.d_min = s.d_max = 1e-3;
  s.skin = 0.2;
  const auto e = estimate_memory(s);
  // Spheres of radius d/2 in the ball of radius d (1 + skin) + d/2, at most at the close packing
  // fraction pi / (3 sqrt 2); each pair counted once.
  const double reach = 1e-3 * 1.2 + 0.5e-3, r = 0.5e-3;
  const double close = 3.14159265358979 / (3.0 * std::sqrt(2.0));
  EXPECT_NEAR(e.pairs_per_particle, 0.5 * close * std::pow(reach / r, 3), 1e-3);
  Scene layer = s;
  layer.dimension = 2;
  EXPECT_GT(e.particles, estimate_memory(layer).particles);        // more arrays per sphere
  EXPECT_GT(e.vtk_snapshot, estimate_memory(layer).vtk_snapshot);  // z and three components
}

TEST(DemResources, EstimateBoundsTheCellsNeighbourList) {
  Scene s;
  s.dimension = 3;
  s.n_particles = 150;
  const Packing packing = prepare(s);
  Oedometer o = make_oedometer(s, packing.loaded, packing.cloud_height);
  o.engine.step();
  const double pairs = static_cast<double>(o.engine.pair_count());
  EXPECT_GT(pairs, 0.0);
  EXPECT_LE(pairs, estimate_memory(s).pairs_per_particle * s.n_particles);
}

TEST(DemResources, EstimateBoundsARealPackingsNeighbourList) {
  Scene s;
  s.n_particles = 60;
  const Packing packing = prepare(s);  // deposited and loaded
  Oedometer o = make_oedometer(s, packing.loaded, packing.cloud_height);
  o.engine.step();  // builds the Verlet list
  const auto e = estimate_memory(s);
  const double pairs = static_cast<double>(o.engine.pair_count());
  EXPECT_GT(pairs, 0.0);
  EXPECT_LE(pairs, e.pairs_per_particle * s.n_particles);
}

TEST(DemResources, GrowsLinearlyInTheParticles) {
  Scene s;
  const auto paper = estimate_memory(s);
  EXPECT_LT(paper.total(), 1024.0 * 1024.0);  // the paper's 407 spheres: well under 1 MiB
  s.n_particles *= 10;
  const auto ten = estimate_memory(s);
  EXPECT_DOUBLE_EQ(ten.particles, 10 * paper.particles);
  EXPECT_DOUBLE_EQ(ten.neighbours, 10 * paper.neighbours);
  EXPECT_DOUBLE_EQ(ten.vtk_snapshot, 10 * paper.vtk_snapshot);
  EXPECT_DOUBLE_EQ(ten.curve, paper.curve);  // set by curve_points alone
}

TEST(DemResources, RefusesAboveTheBoundWithTheEstimate) {
  Scene s;
  s.n_particles = 2'000'000;
  EXPECT_LT(estimate_memory(s).total(), kMemoryBound);
  validate(s);  // large but allowed
  s.n_particles = 10'000'000;
  try {
    validate(s);
    FAIL() << "10^7 particles accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const char* part : {"n_particles = 10000000", "GiB", "neighbour list", "more than the 4 GiB"})
      EXPECT_NE(what.find(part), std::string::npos) << part << " not in " << what;
  }
  s = Scene{};
  s.curve_points = 2'000'000'000;
  try {
    validate(s);
    FAIL() << "2e9 curve points accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("curve_points = 2000000000"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swelldem::dem
