#include "swelldem/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>

#include <fmt/format.h>

#include "swelldem/dem/guards.hpp"
#include "swelldem/error.hpp"
#include "swelldem/parallel.hpp"
#include "swelldem/report/progress.hpp"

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
  const double column_force = force * d_mean / scene.width;  // one column's share of F
  // Two equal spheres: k_c = k0 (harmonic mean of equal stiffnesses), R* = r/2.
  const double r_star = 0.25 * d_mean;
  const double overlap =
      dem::with_contact_law(scene.contact_law, [&](auto law) { return law.overlap(scene.k0, r_star, column_force); });
  return overlap / d_mean;  // eq. 4 at x = 0: u0 = 2 r0 p / K0
}

std::vector<SweepRun> run_sweep(const dem::Scene& scene, const SweepOptions& o) {
  if (o.forces.empty()) throw InputError("a sweep needs at least one force");
  std::vector<SweepRun> runs(o.forces.size());
  report::Progress progress(fmt::format("sweep ({} forces)", o.forces.size()), o.quiet);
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
  std::mutex progress_mutex;
  std::size_t done = 0;
  parallel_for(runs.size(), o.threads, [&](std::size_t i) {
    dem::Scene s = scene;
    s.force = o.forces[i];
    SweepRun& run = runs[i];
    run.force = s.force;
    if (packing) {
      run.result = dem::swell(*packing, s, dem::RunOptions{});  // one progress line for the sweep, not one per run
    } else {
      run.result.stop_message = stop;
    }
    std::vector<double> dh;
    for (const auto& p : run.result.curve) dh.push_back(p.dh_h0);
    run.dem_regime = classify_curve(dh, o.regime_tolerance);
    run.p_over_K0 = equivalent_p_over_K0(s, s.force);
    if (run.p_over_K0 < 0.5) {
      const Model1d m({1.0, s.beta_k, s.gamma_k, s.alpha_r, run.p_over_K0});
      run.model1d_regime = m.analyse(s.x_max).regime;
    } else {
      run.model1d_regime = Regime::compaction;
    }
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    progress.update(static_cast<double>(done) / static_cast<double>(runs.size()),
                    fmt::format("F = {:.3g} N done", s.force));
  });
  return runs;
}

}  // namespace swelldem
