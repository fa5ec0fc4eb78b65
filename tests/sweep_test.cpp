// Tests for include/swelldem/workflow/sweep.hpp: force axis, curve regimes, the 1D
// equivalent load, and thread-count independence of a sweep.
#include "swelldem/workflow/sweep.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"
#include "swelldem/report/run_report.hpp"
#include "swelldem/report/sweep_report.hpp"

namespace swelldem {
namespace {

TEST(LogSpacedForces, PaperDefaults) {
  const auto f = log_spaced_forces(0.01, 5.0, 10);
  ASSERT_EQ(f.size(), 10u);
  EXPECT_DOUBLE_EQ(f.front(), 0.01);
  EXPECT_NEAR(f.back(), 5.0, 1e-14);
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_NEAR(f[i] / f[i - 1], std::pow(500.0, 1.0 / 9.0), 1e-12);
  EXPECT_THROW(log_spaced_forces(0.0, 5.0, 10), InputError);
  EXPECT_THROW(log_spaced_forces(1.0, 0.5, 10), InputError);
}

TEST(ClassifyCurve, ThreeRegimesWithNoiseTolerance) {
  EXPECT_EQ(classify_curve({0.0, 0.01, 0.02, 0.03}, 2e-3), Regime::dilation);
  // A dip within the tolerance at the end is still dilation.
  EXPECT_EQ(classify_curve({0.0, 0.01, 0.03, 0.0295}, 2e-3), Regime::dilation);
  EXPECT_EQ(classify_curve({0.0, 0.02, 0.01, -0.05}, 2e-3), Regime::dilation_compaction);
  EXPECT_EQ(classify_curve({0.0, 0.001, -0.02, -0.05}, 2e-3), Regime::compaction);
}

TEST(EquivalentLoad, HertzOverlapOfOneColumnShare) {
  dem::Scene s;  // defaults: k0 4.29e8, width 16 mm, d 625..800 um
  const double F = 2.0;
  const double d = 0.5 * (s.d_min + s.d_max);
  const double p_over_K0 = equivalent_p_over_K0(s, F);
  // Back through Hertz: (4/3) k0 sqrt(R*) delta^(3/2) must give the column force F d / W.
  const double delta = p_over_K0 * d;
  EXPECT_NEAR(4.0 / 3.0 * s.k0 * std::sqrt(0.25 * d) * std::pow(delta, 1.5), F * d / s.width, 1e-12 * F);
  s.contact_law = dem::ContactLaw::linear;
  EXPECT_NEAR(equivalent_p_over_K0(s, F) * d * s.k0, F * d / s.width, 1e-12 * F);
}

// The 3D cylinder: the same stress on a column of section d², the plate's stress F / (pi D² / 4):
// a contact of the default 16 mm cylinder carries 4 d / (pi D) of the 2D layer's share.
TEST(EquivalentLoad, TheCylinderSharesItsStressOverItsCrossSection) {
  dem::Scene s;
  s.dimension = 3;
  const double F = 2.0, d = 0.5 * (s.d_min + s.d_max), D = s.width;
  const double column_force = F * d * d / (std::numbers::pi * D * D / 4.0);
  const double delta = equivalent_p_over_K0(s, F) * d;
  EXPECT_NEAR(4.0 / 3.0 * s.k0 * std::sqrt(0.25 * d) * std::pow(delta, 1.5), column_force, 1e-12 * column_force);
  s.contact_law = dem::ContactLaw::linear;
  EXPECT_NEAR(equivalent_p_over_K0(s, F) * d * s.k0, column_force, 1e-12 * column_force);
  // The same force: the cylinder's stress is 4 d / (pi D) of the layer's (0.057 at the defaults).
  dem::Scene layer = s;
  layer.dimension = 2;
  EXPECT_NEAR(equivalent_p_over_K0(s, F) / equivalent_p_over_K0(layer, F), 4.0 * d / (std::numbers::pi * D), 1e-12);
}

dem::Scene tiny_scene() {
  dem::Scene s;
  s.n_particles = 24;
  s.width = 4e-3;
  s.steps = 20000;
  s.curve_points = 40;
  return s;
}

TEST(RunSweep, SameCurvesWithOneAndTwoThreads) {
  SweepOptions o;
  o.forces = {0.01, 0.3, 1.0};
  o.threads = 1;
  const auto one = run_sweep(tiny_scene(), o);
  o.threads = 2;
  const auto two = run_sweep(tiny_scene(), o);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    ASSERT_TRUE(one[i].result.complete) << one[i].result.stop_message;
    EXPECT_EQ(report::curve_csv(one[i].result), report::curve_csv(two[i].result)) << "force " << o.forces[i];
    EXPECT_EQ(one[i].dem_regime, two[i].dem_regime);
    EXPECT_EQ(one[i].force, o.forces[i]);
  }
  const auto csv = report::sweep_csv(one);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "force_N,peak_dh_h0,peak_x,final_dh_h0,regime,model1d_regime,p_over_K0,h0_m,complete");
  const auto j = report::sweep_json(one);
  ASSERT_EQ(j["runs"].size(), 3u);
  for (const char* k : {"force", "peak_dh_h0", "peak_x", "final_dh_h0", "regime"}) EXPECT_TRUE(j["runs"][0].contains(k)) << k;
}

// Each force is one run: a force given twice is refused, and forces that share their first 4
// significant digits still get a curve file each.
TEST(RunSweep, EveryForceKeepsItsCurve) {
  EXPECT_THROW(check_sweep_forces({0.5, 0.2, 0.5}), InputError);
  EXPECT_THROW(check_sweep_forces({}), InputError);
  EXPECT_NO_THROW(check_sweep_forces({0.1, 0.1000000001}));
  std::vector<SweepRun> runs(3);
  runs[0].force = 0.1;
  runs[1].force = 0.1000000001;
  runs[2].force = 0.01995262315;
  EXPECT_EQ(report::sweep_curve_names(runs),
            (std::vector<std::string>{"curve_F0.1N.csv", "curve_F0.1000000001N.csv", "curve_F0.01995N.csv"}));
}

// A force stopped by a stability guard (here before any curve point: beta_k so small that the
// load crushes the softened particles) is reported with its cause and regime "none"; the other
// forces' runs are kept.
TEST(RunSweep, AGuardStoppedForceKeepsTheOthers) {
  dem::Scene s = tiny_scene();
  s.beta_k = 1e-4;
  SweepOptions o;
  o.forces = {0.01, 5.0};
  o.threads = 1;
  const auto runs = run_sweep(s, o);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_TRUE(runs[0].result.complete) << runs[0].result.stop_message;
  EXPECT_TRUE(runs[0].dem_regime.has_value());
  EXPECT_FALSE(runs[1].result.complete);
  EXPECT_FALSE(runs[1].result.stop_message.empty());
  if (runs[1].result.curve.empty()) {
    EXPECT_EQ(report::dem_regime_name(runs[1]), "none");
  }
}

}  // namespace
}  // namespace swelldem
