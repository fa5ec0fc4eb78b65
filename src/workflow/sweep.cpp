#include "swelldem/workflow/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/run_result_json.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"

namespace swelldem {

std::vector<double> log_spaced_forces(double lo, double hi, int n) {
  if (!(lo > 0.0 && hi >= lo) || n < 1)
    throw InputError(fmt::format("a force sweep needs 0 < F_min <= F_max and n >= 1, got [{}, {}] N with n = {}", lo,
                                 hi, n));
  std::vector<double> f;
  for (int i = 0; i < n; ++i) f.push_back(n == 1 ? lo : lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return f;
}

Regime classify_curve(const std::vector<double>& dh, double tolerance) {
  if (dh.empty()) throw InputError("cannot classify an empty curve");
  const double peak = *std::max_element(dh.begin(), dh.end());
  if (peak <= tolerance) return Regime::compaction;
  if (dh.back() >= peak - tolerance) return Regime::dilation;
  return Regime::dilation_compaction;
}

double equivalent_p_over_K0(const dem::Scene& scene, double force) {
  const double d_mean = 0.5 * (scene.d_min + scene.d_max);
  // One column's share of F: the plate's stress F / A (A the area it presses on, dem::plate_area) on
  // a column of one mean diameter square, F d² / A: F d / W in the 2D layer (A = W d), 4 F d² / (pi D²)
  // in the 3D cylinder of diameter D.
  const double column_force = scene.dimension == 3 ? force * d_mean * d_mean / dem::plate_area(scene)
                                                   : force * d_mean / scene.width;
  // Two equal spheres: k_c = k0 (harmonic mean of equal stiffnesses), R* = r/2.
  const double r_star = 0.25 * d_mean;
  const double overlap =
      dem::with_contact_law(scene.contact_law, [&](auto law) { return law.overlap(scene.k0, r_star, column_force); });
  return overlap / d_mean;  // eq. 4 at x = 0: u0 = 2 r0 p / K0
}

namespace {

// A force's run with the DEM regime of its curve and the 1D model's at the equivalent load.
SweepRun classified(const dem::Scene& scene, double force, dem::RunResult result, double tolerance) {
  SweepRun run;
  run.force = force;
  run.result = std::move(result);
  std::vector<double> dh;
  for (const auto& p : run.result.curve) dh.push_back(p.dh_h0);
  if (!dh.empty()) run.dem_regime = classify_curve(dh, tolerance);
  run.p_over_K0 = equivalent_p_over_K0(scene, force);
  if (run.p_over_K0 < 0.5) {
    const Model1d m({1.0, scene.beta_k, scene.gamma_k, scene.alpha_r, run.p_over_K0});
    run.model1d_regime = m.analyse(scene.x_max).regime;
  } else {
    run.model1d_regime = Regime::compaction;
  }
  return run;
}

}  // namespace

void check_sweep_forces(const std::vector<double>& forces) {
  if (forces.empty()) throw InputError("a sweep needs at least one force");
  for (std::size_t i = 0; i < forces.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (forces[i] == forces[j])
        throw InputError(fmt::format("the sweep's forces hold {} N twice (entries {} and {}); each force is one run, "
                                     "so give each once",
                                     forces[i], j + 1, i + 1));
}

std::vector<SweepRun> run_sweep(const dem::Scene& scene, const SweepOptions& o) {
  check_sweep_forces(o.forces);
  // One deposition for every force: each run loads the deposited packing under its own force.
  dem::Scene first = scene;
  first.force = o.forces.front();
  std::optional<dem::Packing> packing;
  std::string stop;
  try {
    packing = dem::prepare(first);
  } catch (const dem::GuardStop& e) {
    stop = e.what();
  }
  // The forces over the ranks and threads, one progress line for the sweep, not one per run.
  const auto bytes = distribute::run_members(
      o.forces.size(), o.threads,
      [&](std::size_t i) {
        dem::Scene s = scene;
        s.force = o.forces[i];
        dem::RunResult r;
        if (packing) r = dem::swell(*packing, s, dem::RunOptions{});
        else r.stop_message = stop;
        return distribute::to_bytes(dem::run_result_to_json(r));
      },
      o.progress);
  std::vector<SweepRun> runs;
  for (std::size_t i = 0; i < o.forces.size(); ++i) {
    dem::Scene s = scene;
    s.force = o.forces[i];
    runs.push_back(classified(s, s.force, dem::run_result_from_json(distribute::from_bytes(bytes[i])), o.regime_tolerance));
  }
  return runs;
}

}  // namespace swelldem
