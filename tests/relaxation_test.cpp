// relax() (dem/oedometer.hpp) on a tall narrow column: the 2D layer of 120 grains between walls
// 4 mm apart stands about 16 mm high. After a growth increment the column pushes the plate up for
// a while with almost no net force on any body, so the unbalanced-force ratio alone ends the
// relaxation while the plate still moves; bounding the plate's travel over the last check window
// as well keeps the relaxed height close to a relaxation 1000 times tighter.
#include <cmath>

#include <gtest/gtest.h>

#include "swelldem/dem/oedometer.hpp"
#include "swelldem/dem/preparation.hpp"

namespace {
using namespace swelldem::dem;

Scene tall_column() {
  Scene s;  // the default scene (paper Table 1) in a narrow layer
  s.n_particles = 120;
  s.width = 4e-3;
  s.force = 0.5;
  return s;
}

// The plate's rise over three growth increments of x (0.005 each, from the prepared packing), each
// relaxed to `tolerance`, as a fraction of h0.
double rise_after_three_increments(const Packing& p, double tolerance, bool plate_bounded) {
  Oedometer o = make_oedometer(p.scene, p.loaded, p.cloud_height);
  for (int i = 1; i <= 3; ++i) {
    o.growth.apply(o.engine, 0.005 * i);
    const RelaxResult r = relax(o.engine, tolerance, 2'000'000, {}, 100, 0, PlateRest{plate_bounded, 0.0});
    EXPECT_TRUE(r.converged) << "increment " << i << ", tolerance " << tolerance;
  }
  return (o.engine.plate().y - p.h0) / p.h0;
}

TEST(Relaxation, TallColumnWaitsForThePlate) {
  const Packing p = prepare(tall_column());
  ASSERT_GT(p.h0, 3.5 * p.scene.width);  // a column, not a layer
  // The reference: both bounds at 1e-5 (the ratio alone at 1e-5 gives the same rise within 2e-4 of it).
  const double reference = rise_after_three_increments(p, 1e-5, true);
  ASSERT_GT(reference, 1e-3);  // the grains grew and the plate rose
  const double bound = 0.02 * reference;
  const double with_plate = rise_after_three_increments(p, 1e-2, true);
  const double ratio_only = rise_after_three_increments(p, 1e-2, false);
  EXPECT_NEAR(with_plate, reference, bound);
  EXPECT_GT(std::abs(ratio_only - reference), bound);  // what the plate bound is for (about 9 % high)
}

}  // namespace
