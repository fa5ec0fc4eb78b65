// DEM benchmarks: plain executable, never run by ctest. Each mode answers one question in minutes
// of CPU and prints its table; docs/benchmarks.md records the final figures.
//
//   dem_bench throughput [steps]   default 407-particle scene, one thread: preparation at F = 0.5 N,
//                                  then `steps` (default 100000) swelling steps of the rate driver
//                                  (step + growth hook + guards): particle-steps per CPU second.
//   dem_bench kernels [steps]      what a scene pays for: each specialised kernel against the
//                                  general kernel on the same scene (mu = 0, x unchanged, g = 0, the
//                                  two-particle column), interleaved repetitions, 95 % CI.
//   dem_bench prepare [seeds] [F] [key=value ...]  the preparation: CPU time per packing (seeds
//                                  1..seeds, default 32, F default 0.5 N, scene overrides after),
//                                  and the seed-mean curve (quasi-static driver, qs_tolerance 1e-2,
//                                  25 points) against the stored seed mean of many packings made
//                                  with every body at k0 throughout (bench/reference/F<F>N_seed_mean_qs.csv).
//   dem_bench reload [seeds] [k0_factor] [F]  a packing prepared at the default k0 and F = 0.5 N, used
//                                  at k0_factor x k0 (default 0.909: the fit of the shipped data) and F:
//                                  loaded again from its deposit against a fresh preparation at the
//                                  new values, same seeds: CPU time and the paired seed-mean difference.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <filesystem>

#include <fmt/format.h>

#include "seed_mean_reference.hpp"
#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/io/table.hpp"
#include "swelldem/material.hpp"

using namespace swelldem::dem;

namespace {

// CPU time of this process: on a shared machine, wall time also counts the time other jobs held the core.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The swelling phase's oedometer on a prepared packing (what swell() starts from).
Oedometer swelling_oedometer(const Packing& p, const Scene& s) {
  Oedometer o = make_oedometer(s, p.loaded, p.cloud_height);
  o.h0 = p.h0;
  o.phase = Phase::swelling;
  o.engine.evaluate_forces();
  return o;
}

void throughput(long steps) {
  Scene s;
  s.force = 0.5;
  const double c0 = cpu_seconds();
  const Packing p = prepare(s);
  const double c_prep = cpu_seconds() - c0;
  Oedometer o = swelling_oedometer(p, s);
  const swelldem::GrowthLaw law(s.x_max, static_cast<double>(steps) / std::log(100.0));
  const double c1 = cpu_seconds();
  for (long k = 1; k <= steps; ++k) {
    o.engine.step();
    o.growth.apply(o.engine, law.x(static_cast<double>(k)));
    check_guards(o, k % 100 == 0);
  }
  const double c_swell = cpu_seconds() - c1;
  const double n = s.n_particles;
  std::printf("DEM throughput, default scene (%d particles, F = %g N), one thread, CPU time\n", s.n_particles, s.force);
  std::printf("  preparation %ld deposition + %ld loading steps: %.3f s\n", p.deposition_steps, p.loading_steps, c_prep);
  std::printf("  swelling    %ld steps: %.3f s, %.4g particle-steps/s, %.2f us/step (x -> %.3f; pairs %zu, builds %ld)\n",
              steps, c_swell, steps * n / c_swell, 1e6 * c_swell / steps, o.growth.x(), o.engine.pair_count(),
              o.engine.neighbour_builds());
}

// Interleaved repetitions of a general/specialised pair: rep k times the general variant, then the
// specialised one, so slow phases of a shared machine hit both alike. Prints the median time per
// step of each and the geometric mean of the per-repetition ratios with its 95 % confidence
// interval (Student t on the log ratios); "measurably faster" = the interval lies above 1.
template <class General, class Special>
void time_pair(const char* what, int reps, double per, General general, Special special) {
  std::vector<double> g, sp, lr;
  for (int k = 0; k < reps; ++k) {
    g.push_back(general());
    sp.push_back(special());
    lr.push_back(std::log(g.back() / sp.back()));
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  double mean = 0, var = 0;
  for (double v : lr) mean += v / reps;
  for (double v : lr) var += (v - mean) * (v - mean) / (reps - 1);
  const double half = swelldem::fit::student_t95(reps - 1) * std::sqrt(var / reps);
  const double lo = std::exp(mean - half), hi = std::exp(mean + half);
  std::printf("  %-44s %9.4f -> %9.4f us/step   speed-up %.3fx (95%% CI %.3f-%.3f, %d reps)%s\n", what,
              1e6 * median(g) / per, 1e6 * median(sp) / per, std::exp(mean), lo, hi, reps,
              lo > 1.0 ? "  measurably faster" : "  NOT measurably faster");
}

void kernels(long steps) {
  Scene s;
  s.force = 0.5;
  const Packing packing = prepare(s);
  const swelldem::GrowthLaw law(s.x_max, static_cast<double>(steps) / std::log(100.0));
  const int reps = 25;
  // `steps` swelling steps of the rate driver from a copy of `start`, CPU seconds.
  auto swell_steps = [&](Oedometer o, bool grow) {
    const double c0 = cpu_seconds();
    for (long k = 1; k <= steps; ++k) {
      o.engine.step();
      if (grow) o.growth.apply(o.engine, law.x(static_cast<double>(k)));
      check_guards(o, k % 100 == 0);
    }
    return cpu_seconds() - c0;
  };
  // The prepared packing in a scene with other engine parameters.
  auto variant = [&](auto&& change) {
    Scene q = s;
    change(q);
    return swelling_oedometer(packing, q);
  };
  std::printf("kernel variants on the default packing at F = 0.5 N, %ld swelling steps per run, CPU time, general "
              "kernel -> specialised kernel on the same scene\n",
              steps);
  const Oedometer frictionless = variant([](Scene& q) { q.mu = q.mu_wall = 0.0; });
  // mu = 0: the general kernel run with mu = 0 does all the tangential work (the spring is capped
  // at mu F_n = 0) and integrates the spin; the frictionless kernel does neither.
  Oedometer mu0_general = frictionless;
  mu0_general.engine.set_friction(0.0, 1e-300);  // a friction coefficient > 0 selects the general kernel
  time_pair("mu = 0 (no tangential history, no rotation)", reps, double(steps),
            [&] { return swell_steps(mu0_general, true); }, [&] { return swell_steps(frictionless, true); });
  // x unchanged (e.g. a relaxation at fixed x): the general path updates radius, mass, inertia and
  // stiffness after every step anyway; Growth::apply skips the update when x did not change.
  const Oedometer base = swelling_oedometer(packing, s);
  auto hold_x = [&](bool general) {
    Oedometer o = base;
    const double c0 = cpu_seconds();
    for (long k = 1; k <= steps; ++k) {
      o.engine.step();
      if (general) o.growth.update(o.engine);
      else o.growth.apply(o.engine, 0.0);
      check_guards(o, k % 100 == 0);
    }
    return cpu_seconds() - c0;
  };
  time_pair("x unchanged (no radius / stiffness update)", reps, double(steps), [&] { return hold_x(true); },
            [&] { return hold_x(false); });
  // g = 0: the general kernel with a zero gravity vector still adds m g in every kick; the g = 0
  // kernel has no gravity term. Selected by g != 0, so the general kernel is forced with a tiny g.
  const Oedometer g0 = variant([](Scene& q) { q.gravity = 0.0; });
  const Oedometer g_tiny = variant([](Scene& q) { q.gravity = 1e-300; });
  // The gravity term is ~1 % of a step: four times the repetitions, to resolve it.
  time_pair("g = 0 (no gravity term)", 4 * reps, double(steps), [&] { return swell_steps(g_tiny, true); },
            [&] { return swell_steps(g0, true); });
  // Two-particle column (the paper's 1D system: two spheres between the bottom wall and the plate,
  // friction, gravity, damping and growth as in the default scene): every pair listed once
  // (all_pairs_max = 8, no neighbour search) against the cell-list search (all_pairs_max = 0).
  const long col_steps = 20 * steps;
  auto column = [&](std::size_t all_pairs_max) {
    const double r0 = 0.35e-3;
    Particles p;
    p.add(0.5 * 16e-3, r0, r0, s.rho, s.k0);
    p.add(0.5 * 16e-3, 3 * r0, r0, s.rho, s.k0);
    EngineParams q = engine_params(s);
    q.all_pairs_max = all_pairs_max;
    Engine e(q, p);
    e.plate() = Plate{true, 4 * r0, 0.0, 1e-6, 0.0105, 0.0};
    Growth growth(swelldem::SwellingLaw(s.alpha_r), swelldem::SofteningLaw(s.k0, s.beta_k, s.gamma_k), e.particles());
    const swelldem::GrowthLaw claw(s.x_max, static_cast<double>(col_steps) / std::log(100.0));
    const double c0 = cpu_seconds();
    for (long k = 1; k <= col_steps; ++k) {
      e.step();
      growth.apply(e, claw.x(static_cast<double>(k)));
    }
    const double c = cpu_seconds() - c0;
    if (e.first_non_finite() >= 0) {
      std::printf("two-particle column went non-finite\n");
      std::exit(1);
    }
    return c;
  };
  time_pair("two-particle column (no neighbour search)", reps, double(col_steps), [&] { return column(0); },
            [&] { return column(8); });
}

// The swelling settings the ensemble uses: quasi-static, qs_tolerance 1e-2, 25 points.
Scene ensemble_driver(Scene s) {
  s.driver = Driver::quasi_static;
  s.qs_tolerance = 1e-2;
  s.curve_points = 25;
  return s;
}

using swelldem::bench::read_seed_mean;
using swelldem::bench::SeedMean;

void prepare_study(int seeds, double force, const std::vector<std::string>& overrides) {
  Scene s = ensemble_driver(Scene{});
  s.force = force;
  for (const auto& kv : overrides) set_override(s, kv);
  const SeedMean ref = read_seed_mean(force);
  std::printf("preparation at F = %g N, seeds 1-%d, one thread, CPU time; swelling: quasi-static, qs_tolerance 1e-2, "
              "25 points; settings:%s\n",
              force, seeds, overrides.empty() ? " the defaults" : "");
  for (const auto& kv : overrides) std::printf("  %s\n", kv.c_str());
  std::vector<std::vector<double>> curves;
  std::vector<double> x;
  double cpu = 0;
  long dep = 0, load = 0;
  for (int k = 1; k <= seeds; ++k) {
    s.seed = static_cast<std::uint64_t>(k);
    const double c0 = cpu_seconds();
    const Packing p = prepare(s);
    cpu += cpu_seconds() - c0;
    dep += p.deposition_steps;
    load += p.loading_steps;
    const RunResult r = swell(p, s, RunOptions{});
    if (!r.complete) {
      std::printf("seed %d stopped: %s\n", k, r.stop_message.c_str());
      std::exit(1);
    }
    std::vector<double> y;
    x.clear();
    for (const auto& q : r.curve) {
      y.push_back(q.dh_h0);
      x.push_back(q.x);
    }
    curves.push_back(y);
  }
  std::printf("preparation per packing: %.3f s CPU, %.0f deposition + %.0f loading steps\n", cpu / seeds,
              double(dep) / seeds, double(load) / seeds);
  // Seed mean against the stored one at the same x, with the standard error of the difference.
  std::printf("%8s %10s %10s %10s %10s %8s\n", "x", "mean", "stored", "diff", "se_diff", "|z|");
  double worst = 0, sum_z2 = 0;
  int points = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    std::size_t j = 0;
    while (j + 1 < ref.x.size() && std::abs(ref.x[j] - x[i]) > 1e-9) ++j;
    if (std::abs(ref.x[j] - x[i]) > 1e-9) continue;
    double m = 0, v = 0;
    for (const auto& c : curves) m += c[i] / seeds;
    for (const auto& c : curves) v += (c[i] - m) * (c[i] - m) / (seeds - 1);
    const double se = std::sqrt(v / seeds + ref.sd[j] * ref.sd[j] / ref.seeds), z = (m - ref.mean[j]) / se;
    worst = std::max(worst, std::abs(z));
    sum_z2 += z * z;
    ++points;
    if (i % 5 == 0 || i + 1 == x.size())
      std::printf("%8.4f %10.5f %10.5f %+10.5f %10.5f %8.2f\n", x[i], m, ref.mean[j], m - ref.mean[j], se, std::abs(z));
  }
  std::printf("largest |z| over %d points: %.2f; RMS z: %.2f (neighbouring points are correlated: a shift of the "
              "whole curve shows as a run of same-signed z)\n",
              points, worst, std::sqrt(sum_z2 / points));
}

// A stored packing used at another k0 and force: loaded again from its deposit (deposited at the
// stored k0) against a fresh preparation at the new values (deposited at the new k0), same seeds.
void reload_study(int seeds, double k0_factor, double force) {
  Scene stored = ensemble_driver(Scene{});
  Scene target = stored;
  target.k0 = stored.k0 * k0_factor;
  target.force = force;
  std::printf("a packing prepared at k0 = %.4g N/m2, F = %g N, used at k0 = %.4g N/m2, F = %g N: loaded again from its "
              "deposit, against a fresh preparation at the new values; seeds 1-%d, CPU time\n",
              stored.k0, stored.force, target.k0, target.force, seeds);
  std::vector<std::vector<double>> a, b;
  double cpu_reload = 0, cpu_fresh = 0;
  for (int k = 1; k <= seeds; ++k) {
    stored.seed = target.seed = static_cast<std::uint64_t>(k);
    const Packing p = prepare(stored);
    double c0 = cpu_seconds();
    const Packing reloaded = packing_for(p, target);
    cpu_reload += cpu_seconds() - c0;
    c0 = cpu_seconds();
    const Packing fresh = prepare(target);
    cpu_fresh += cpu_seconds() - c0;
    for (auto [packing, out] : {std::pair{&reloaded, &a}, std::pair{&fresh, &b}}) {
      const RunResult r = swell(*packing, target, RunOptions{});
      if (!r.complete) {
        std::printf("seed %d stopped: %s\n", k, r.stop_message.c_str());
        std::exit(1);
      }
      std::vector<double> y;
      for (const auto& q : r.curve) y.push_back(q.dh_h0);
      out->push_back(y);
    }
  }
  std::printf("per packing: loading again %.3f s CPU, fresh preparation %.3f s CPU\n", cpu_reload / seeds,
              cpu_fresh / seeds);
  std::printf("%8s %10s %10s %10s %10s %8s\n", "point", "reloaded", "fresh", "diff", "se_paired", "|z|");
  double worst = 0, sum_z2 = 0;
  const std::size_t m = a.front().size();
  for (std::size_t i = 1; i < m; ++i) {
    double ma = 0, mb = 0, md = 0, vd = 0;
    for (int k = 0; k < seeds; ++k) {
      ma += a[k][i] / seeds;
      mb += b[k][i] / seeds;
      md += (a[k][i] - b[k][i]) / seeds;
    }
    for (int k = 0; k < seeds; ++k) vd += (a[k][i] - b[k][i] - md) * (a[k][i] - b[k][i] - md) / (seeds - 1);
    const double se = std::sqrt(vd / seeds), z = se > 0 ? md / se : 0.0;
    worst = std::max(worst, std::abs(z));
    sum_z2 += z * z;
    if (i % 5 == 0 || i + 1 == m) std::printf("%8zu %10.5f %10.5f %+10.5f %10.5f %8.2f\n", i, ma, mb, md, se, std::abs(z));
  }
  std::printf("largest |z| over %zu points: %.2f; RMS z: %.2f\n", m - 1, worst, std::sqrt(sum_z2 / double(m - 1)));
}

}  // namespace

int main(int argc, char** argv) try {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line, also into a log file
  const std::string mode = argc > 1 ? argv[1] : "";
  const long arg = argc > 2 ? std::atol(argv[2]) : 0;
  if (mode == "throughput") throughput(arg > 0 ? arg : 100000);
  else if (mode == "kernels") kernels(arg > 0 ? arg : 20000);
  else if (mode == "prepare")
    prepare_study(arg > 0 ? static_cast<int>(arg) : 32, argc > 3 ? std::atof(argv[3]) : 0.5,
                  std::vector<std::string>(argv + std::min(argc, 4), argv + argc));
  else if (mode == "reload")
    reload_study(arg > 0 ? static_cast<int>(arg) : 32, argc > 3 ? std::atof(argv[3]) : 0.909,
                 argc > 4 ? std::atof(argv[4]) : 0.5);
  else {
    std::printf("usage: dem_bench throughput|kernels|prepare|reload [N] ...\n");
    return 1;
  }
  return 0;
} catch (const GuardStop& stop) {
  std::printf("run stopped: %s\n", stop.what());
  return 1;
}
