// DEM benchmarks (issue 4 targets; plain executable, not a test).
//
//   dem_bench throughput [steps]   default 407-particle scene, one thread: deposition and loading
//                                  at F = 0.5 N, then `steps` (default 100000) swelling steps of the
//                                  rate driver (step + growth hook + guards), timed alone.
//                                  Prints particle-steps/s (target >= 2e7).
//   dem_bench reference            makes bench/reference/F0.5N.csv (x, dh_h0): the quasi-static driver at
//                                  a very tight tolerance on the default packing (seed 1, F = 0.5 N),
//                                  checked against the rate driver at its slowest and a looser
//                                  quasi-static run (differences printed). See bench/README.md.
//   dem_bench error                run time against error at F = 0.5 N against the STORED reference
//                                  bench/reference/F0.5N.csv: the rate driver (several step counts) and
//                                  the quasi-static driver (several tolerances), all from one prepared
//                                  packing: swelling-phase CPU and wall time, max and RMS error of
//                                  dh/h0(x). Writes bench/results/error_F0.5N.csv and .png.
//   dem_bench seeds F first last [cheap]  the many-seed study in parts (one file per seed in bench/results/seeds_F<F>N/;
//                                  cheap: without the settings costlier than rate at 1e5 steps);
//   dem_bench seeds_add F first last  adds settings added later to the seeds already written;
//   dem_bench seeds_stats F [last] seeds 1..last (default: all) — seed-mean errors, their noise floor and systematic part, verdict, plot.
//   dem_bench kernels [steps]      what a scene pays for (issue 6 item 4): each specialised kernel against
//                                  the general kernel on the same scene (mu = 0, x unchanged, g = 0, the
//                                  two-particle column), interleaved repetitions, median and range.
//   dem_bench dt                   the time step re-estimated as the stiffness falls against dt fixed at
//                                  its start value (quasi-static driver, F = 0.5 N): steps, CPU, error.
//   dem_bench relax_trace [F] [increments]  what one quasi-static relaxation looks like (seed 1): after
//                                  each of the first increments (25 curve points, growth cap 0.5), the
//                                  unbalanced-force ratio, the plate's rise and the kinetic energy
//                                  (relative to the elastic energy) every 20 steps, 2 000 steps long.
//   dem_bench convergence [steps]  full default runs at F = 0.5 N with `steps` (default: the scene's)
//                                  and 2 x steps swelling steps: wall time of each (target < 30 s for
//                                  the first) and the max / RMS difference of dh/h0(x) between them.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <random>
#include <fmt/format.h>

#include "swelldem/dem/drivers.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/dem/growth.hpp"
#include "swelldem/material.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/io/table.hpp"
#include "swelldem/report/plot.hpp"

#ifndef SWELLDEM_BENCH_DIR
#define SWELLDEM_BENCH_DIR "bench"
#endif

using namespace swelldem::dem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// CPU time of this process: on a shared machine, wall time also counts the time other jobs held the core.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void throughput(long steps) {
  Scene s;
  s.force = 0.5;
  auto o = build_oedometer(s);
  auto t0 = std::chrono::steady_clock::now();
  const long dep = deposit(*o);
  const double t_dep = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const long load = load_plate(*o);
  const double t_load = seconds_since(t0);
  o->phase = "swelling";
  const swelldem::GrowthLaw law(s.x_max, static_cast<double>(steps) / std::log(100.0));
  t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  for (long k = 1; k <= steps; ++k) {
    o->engine.step();
    o->growth.apply(o->engine, law.x(static_cast<double>(k)));
    o->check_guards(k % 100 == 0);
  }
  const double t_swell = seconds_since(t0), c_swell = cpu_seconds() - c0;
  const double n = s.n_particles;
  std::printf("DEM throughput, default scene (%d particles, F = %g N), one thread\n", s.n_particles, s.force);
  std::printf("  phase        steps     wall_s   particle-steps/s   us/step\n");
  std::printf("  deposition %8ld  %8.3f   %12.4g   %8.2f\n", dep, t_dep, dep * n / t_dep, 1e6 * t_dep / dep);
  std::printf("  loading    %8ld  %8.3f   %12.4g   %8.2f\n", load, t_load, load * n / t_load, 1e6 * t_load / load);
  std::printf("  swelling   %8ld  %8.3f   %12.4g   %8.2f   (x -> %.3f; pairs in list %zu, contacts %ld, builds %ld)\n",
              steps, t_swell, steps * n / t_swell, 1e6 * t_swell / steps, o->growth.x(), o->engine.pair_count(),
              o->engine.stats().pair_contacts + o->engine.stats().wall_contacts, o->engine.neighbour_builds());
  std::printf("  swelling, CPU time: %.3f s -> %.4g particle-steps per CPU second (%.2f us/step)\n", c_swell,
              steps * n / c_swell, 1e6 * c_swell / steps);
}

struct Curve {
  std::vector<double> x, y;
};
double interp(const Curve& c, double x) {
  for (std::size_t i = 1; i < c.x.size(); ++i)
    if (c.x[i] >= x) {
      const double t = c.x[i] > c.x[i - 1] ? (x - c.x[i - 1]) / (c.x[i] - c.x[i - 1]) : 0.0;
      return c.y[i - 1] + t * (c.y[i] - c.y[i - 1]);
    }
  return c.y.back();
}

void convergence(long steps) {
  Scene s;
  s.force = 0.5;
  if (steps > 0) s.steps = steps;
  Curve c[2];
  for (int k = 0; k < 2; ++k) {
    Scene q = s;
    q.steps = s.steps * (k + 1);
    const RunResult r = run_oedometer(q, RunOptions{});
    if (!r.complete) {
      std::printf("run with %ld steps stopped: %s\n", q.steps, r.stop_message.c_str());
      std::exit(1);
    }
    for (const auto& p : r.curve) {
      c[k].x.push_back(p.x);
      c[k].y.push_back(p.dh_h0);
    }
    std::printf("F = 0.5 N, %7ld swelling steps: %8ld steps in all, %6.2f s, h0 = %.6g m, peak %.5f at x = %.3f, "
                "final %.5f\n",
                q.steps, r.steps, r.wall_s, r.h0, r.peak_dh_h0, r.peak_x, r.final_dh_h0);
  }
  double mx = 0, ss = 0;
  const int m = 200;
  const double top = std::min(c[0].x.back(), c[1].x.back());
  for (int i = 0; i <= m; ++i) {
    const double x = top * i / m, d = interp(c[0], x) - interp(c[1], x);
    mx = std::max(mx, std::abs(d));
    ss += d * d;
  }
  std::printf("difference of dh/h0(x) between the two runs: max %.3g, RMS %.3g (over %d points in x)\n", mx,
              std::sqrt(ss / (m + 1)), m + 1);
}

// Interleaved repetitions of a general/specialised pair: rep k times the general variant, then the
// specialised one, so slow phases of a shared machine hit both alike. Prints the median time per
// step of each and the geometric mean of the per-repetition ratios with its 95 % confidence
// interval (Student t on the log ratios); "measurably faster" = the interval lies above 1.
struct PairTiming {
  double general_us, special_us, ratio, lo, hi;
};
template <class General, class Special>
PairTiming time_pair(const char* what, int reps, double per, General general, Special special) {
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
  const PairTiming t{1e6 * median(g) / per, 1e6 * median(sp) / per, std::exp(mean), std::exp(mean - half),
                     std::exp(mean + half)};
  std::printf("  %-44s %9.4f -> %9.4f us/step   speed-up %.3fx (95%% CI %.3f-%.3f, %d reps)%s\n", what, t.general_us,
              t.special_us, t.ratio, t.lo, t.hi, reps, t.lo > 1.0 ? "  measurably faster" : "  NOT measurably faster");
  return t;
}

void kernels(long steps) {
  Scene s;
  s.force = 0.5;
  auto prepared = build_oedometer(s);
  deposit(*prepared);
  load_plate(*prepared);
  prepared->phase = "swelling";
  const swelldem::GrowthLaw law(s.x_max, static_cast<double>(steps) / std::log(100.0));
  const int reps = 25;
  // `steps` swelling steps of the rate driver from a copy of `start`, CPU seconds.
  auto swell_steps = [&](Oedometer o, bool grow) {
    const double c0 = cpu_seconds();
    for (long k = 1; k <= steps; ++k) {
      o.engine.step();
      if (grow) o.growth.apply(o.engine, law.x(static_cast<double>(k)));
      o.check_guards(k % 100 == 0);
    }
    return cpu_seconds() - c0;
  };
  // The prepared packing in a fresh engine with other parameters (a scene that was set up so).
  auto fresh = [&](auto&& change) {
    Oedometer o = *prepared;
    EngineParams q = o.engine.params();
    change(q);
    const Plate plate = o.engine.plate();
    o.engine = Engine(q, o.engine.particles());
    o.engine.plate() = plate;
    return o;
  };
  std::printf("kernel variants on the default packing at F = 0.5 N, %ld swelling steps per run, CPU time, general "
              "kernel -> specialised kernel on the same scene\n",
              steps);
  const Oedometer frictionless = fresh([](EngineParams& q) { q.mu = q.mu_wall = 0.0; });
  // mu = 0: the general kernel run with mu = 0 does all the tangential work (the spring is capped
  // at mu F_n = 0) and integrates the spin; the frictionless kernel does neither.
  Oedometer mu0_general = frictionless;
  mu0_general.engine.set_friction(0.0, 1e-300);  // a friction coefficient > 0 selects the general kernel
  time_pair("mu = 0 (no tangential history, no rotation)", reps, double(steps),
            [&] { return swell_steps(mu0_general, true); }, [&] { return swell_steps(frictionless, true); });
  // x unchanged (e.g. a relaxation at fixed x): the general path updates radius, mass, inertia and
  // stiffness after every step anyway; Growth::apply skips the update when x did not change.
  auto hold_x = [&](bool general) {
    Oedometer o = *prepared;
    const double x0 = o.growth.x();
    const double c0 = cpu_seconds();
    for (long k = 1; k <= steps; ++k) {
      o.engine.step();
      if (general) o.growth.update(o.engine);
      else o.growth.apply(o.engine, x0);
      o.check_guards(k % 100 == 0);
    }
    return cpu_seconds() - c0;
  };
  time_pair("x unchanged (no radius / stiffness update)", reps, double(steps), [&] { return hold_x(true); },
            [&] { return hold_x(false); });
  // g = 0: the general kernel with a zero gravity vector still adds m g in every kick; the g = 0
  // kernel has no gravity term. Selected by g != 0, so the general kernel is forced with a tiny g.
  const Oedometer g0 = fresh([](EngineParams& q) { q.gx = q.gy = 0.0; });
  const Oedometer g_tiny = fresh([](EngineParams& q) {
    q.gx = 0.0;
    q.gy = -1e-300;
  });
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
    EngineParams q = prepared->engine.params();
    q.all_pairs_max = all_pairs_max;
    Engine e(q, p);
    e.plate() = Plate{true, 4 * r0, 0.0, 1e-6, 0.0105, 0.0};
    Growth growth(swelldem::SwellingLaw(s.alpha_r), swelldem::SofteningLaw(s.k0, s.beta_k, s.gamma_k),
                  e.particles());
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

double rms_error(const Curve& a, const Curve& ref, double* max_err) {
  double mx = 0, ss = 0;
  int n = 0;
  for (std::size_t i = 0; i < ref.x.size(); ++i) {
    if (ref.x[i] > a.x.back()) break;
    const double d = interp(a, ref.x[i]) - ref.y[i];
    mx = std::max(mx, std::abs(d));
    ss += d * d;
    ++n;
  }
  *max_err = mx;
  return std::sqrt(ss / std::max(n, 1));
}

// ---- issue 6: stored reference and run time against error ----

const std::filesystem::path kBenchDir = SWELLDEM_BENCH_DIR;

// One prepared packing (deposited and loaded) and the time it took.
struct Prepared {
  std::unique_ptr<Oedometer> o;
  double cpu_s = 0, wall_s = 0;
  long steps = 0;
};
Prepared prepare(const Scene& s) {
  Prepared p;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  p.o = build_oedometer(s);
  deposit(*p.o);
  load_plate(*p.o);
  p.o->phase = "swelling";
  p.cpu_s = cpu_seconds() - c0;
  p.wall_s = seconds_since(t0);
  p.steps = p.o->engine.step_count();
  return p;
}

struct Swell {
  Curve c;
  double cpu_s = 0, wall_s = 0;
  long steps = 0;
  long unconverged = 0;
};
// The swelling phase only, from a copy of the prepared packing, with the driver settings of `s`
// (the same calls as run_oedometer after load_plate).
Swell swell(const Prepared& p, const Scene& s) {
  Oedometer o = *p.o;
  o.scene = s;
  RunResult r;
  r.h0 = o.h0;
  const RunOptions opt{};
  Swell out;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  const long before = o.engine.step_count();
  auto driver = make_driver(s);  // a GuardStop propagates: main() reports it, `seeds` records it
  Recorder rec(o, r, opt, {});
  rec.after_step(0, 0.0, true);
  driver->run(o, rec);
  out.cpu_s = cpu_seconds() - c0;
  out.wall_s = seconds_since(t0);
  out.steps = o.engine.step_count() - before;
  out.unconverged = r.unconverged_increments;
  for (const auto& q : r.curve) {
    out.c.x.push_back(q.x);
    out.c.y.push_back(q.dh_h0);
  }
  return out;
}

// The quasi-static settings of the stored studies were run with the criterion checked every 100
// steps and the scene's own damping in the relaxations: pinned here, so that a change of the
// scene defaults cannot change what a stored column means.
Scene quasi_static(Scene s, double tol, double max_growth) {
  s.driver = "quasi_static";
  s.qs_tolerance = tol;
  s.qs_max_growth = max_growth;
  s.qs_check_every = 100;
  s.qs_local_damping = -1;
  return s;
}
Scene rate(Scene s, long steps) {
  s.driver = "rate";
  s.steps = steps;
  return s;
}

std::string curve_text(const Curve& c) {
  std::string t = "x,dh_h0\n";
  for (std::size_t i = 0; i < c.x.size(); ++i) t += fmt::format("{:.10g},{:.10g}\n", c.x[i], c.y[i]);
  return t;
}
Curve read_curve(const std::filesystem::path& path) {
  const swelldem::io::Table t = swelldem::io::read_csv(path.string());
  const int cx = t.column("x"), cy = t.column("dh_h0");
  if (cx < 0 || cy < 0) {
    std::printf("%s: expected columns x,dh_h0\n", path.string().c_str());
    std::exit(2);
  }
  Curve c;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    c.x.push_back(t.number(i, cx));
    c.y.push_back(t.number(i, cy));
  }
  return c;
}

// Reference settings at F = 0.5 N (bench/README.md): tight tolerance, small increments.
constexpr double kRefTol = 1e-7, kRefGrowth = 0.25;
constexpr long kRefRateSteps = 3200000;

void reference() {
  Scene base;  // the default scene: 407 particles, seed 1
  base.force = 0.5;
  const Prepared p = prepare(base);
  std::printf("reference at F = %g N, %d particles, seed %llu: preparation %ld steps, %.1f s CPU\n", base.force,
              base.n_particles, static_cast<unsigned long long>(base.seed), p.steps, p.cpu_s);
  const Swell ref = swell(p, quasi_static(base, kRefTol, kRefGrowth));
  std::printf("  reference: quasi_static qs_tolerance=%g qs_max_growth=%g: %ld steps, %.1f s CPU, %ld unconverged\n",
              kRefTol, kRefGrowth, ref.steps, ref.cpu_s, ref.unconverged);
  const std::filesystem::path out = kBenchDir / "reference" / "F0.5N.csv";
  std::filesystem::create_directories(out.parent_path());
  swelldem::io::write_file_atomic(out, curve_text(ref.c));
  std::printf("  written %s (%zu points)\n", out.string().c_str(), ref.c.x.size());
  struct Check {
    const char* what;
    Scene s;
  } checks[] = {{"quasi_static qs_tolerance=1e-6 qs_max_growth=0.5", quasi_static(base, 1e-6, 0.5)},
                {"quasi_static qs_tolerance=1e-7 qs_max_growth=0.5", quasi_static(base, 1e-7, 0.5)},
                {"rate steps=3.2e6 (slowest)", rate(base, kRefRateSteps)}};
  for (const auto& ch : checks) {
    const Swell w = swell(p, ch.s);
    double mx = 0;
    const double rms = rms_error(w.c, ref.c, &mx);
    std::printf("  check %-50s %9ld steps %7.1f s CPU: vs reference max %.3g RMS %.3g\n", ch.what, w.steps, w.cpu_s,
                mx, rms);
  }
}

void error_stored() {
  const std::filesystem::path ref_path = kBenchDir / "reference" / "F0.5N.csv";
  const Curve ref = read_curve(ref_path);
  Scene base;
  base.force = 0.5;
  const Prepared p = prepare(base);
  std::printf("run time against error, F = 0.5 N, default packing (seed 1), reference %s\n", ref_path.string().c_str());
  std::printf("preparation (deposition + loading, common to every setting): %ld steps, %.2f s CPU, %.2f s wall\n",
              p.steps, p.cpu_s, p.wall_s);
  struct Row {
    std::string driver, setting;
    long steps;
    double cpu, wall, mx, rms;
  };
  std::vector<Row> rows;
  auto run = [&](const std::string& driver, const std::string& setting, const Scene& s) {
    const Swell w = swell(p, s);
    double mx = 0;
    const double rms = rms_error(w.c, ref, &mx);
    rows.push_back({driver, setting, w.steps, w.cpu_s, w.wall_s, mx, rms});
    std::printf("%-13s %-30s %9ld %9.2f %9.2f %10.3g %10.3g\n", driver.c_str(), setting.c_str(), w.steps, w.cpu_s,
                w.wall_s, mx, rms);
    std::fflush(stdout);
  };
  std::printf("%-13s %-30s %9s %9s %9s %10s %10s\n", "driver", "setting", "steps", "cpu_s", "wall_s", "max_err",
              "rms_err");
  for (long n : {100000L, 200000L, 400000L, 800000L, 1600000L, 3200000L})
    run("rate", fmt::format("steps={}", n), rate(base, n));
  for (double tol : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6})
    run("quasi_static", fmt::format("qs_tolerance={:g}", tol), quasi_static(base, tol, base.qs_max_growth));
  for (double tol : {1e-5, 1e-6}) {
    Scene s = quasi_static(base, tol, base.qs_max_growth);
    s.qs_curve_tolerance = 1e-4;
    run("quasi_static", fmt::format("qs_tolerance={:g},curve_tol=1e-4", tol), s);
  }
  // CSV and plot.
  std::string csv = "driver,setting,swelling_steps,cpu_s,wall_s,max_err,rms_err\n";
  for (const auto& r : rows)
    csv += fmt::format("{},\"{}\",{},{:.4g},{:.4g},{:.4g},{:.4g}\n", r.driver, r.setting, r.steps, r.cpu, r.wall, r.mx,
                       r.rms);
  const std::filesystem::path out = kBenchDir / "results" / "error_F0.5N.csv";
  std::filesystem::create_directories(out.parent_path());
  swelldem::io::write_file_atomic(out, csv);
  std::printf("written %s\n", out.string().c_str());
  // Verdict at RMS <= 1e-3.
  const double target = 1e-3;
  const Row *best = nullptr, *best_rate = nullptr;
  double min_rms = 1e300;
  for (const auto& r : rows) {
    min_rms = std::min(min_rms, r.rms);
    if (r.rms <= target && (!best || r.cpu < best->cpu)) best = &r;
    if (r.driver == "rate" && r.rms <= target && (!best_rate || r.cpu < best_rate->cpu)) best_rate = &r;
  }
  if (!best) {
    std::printf("no setting reaches RMS <= %g (smallest RMS %.3g)\n", target, min_rms);
  } else {
    std::printf("fastest setting at RMS <= %g: %s %s, %.2f s CPU (RMS %.3g)\n", target, best->driver.c_str(),
                best->setting.c_str(), best->cpu, best->rms);
    if (best_rate)
      std::printf("fastest rate setting at RMS <= %g: %s, %.2f s CPU (RMS %.3g): speed-up %.1fx (swelling phase), "
                  "%.1fx (with the common preparation)\n",
                  target, best_rate->setting.c_str(), best_rate->cpu, best_rate->rms, best_rate->cpu / best->cpu,
                  (best_rate->cpu + p.cpu_s) / (best->cpu + p.cpu_s));
    else
      std::printf("no rate setting tested reaches RMS <= %g\n", target);
  }
  if (swelldem::report::gnuplot_available()) {
    std::vector<std::vector<double>> ra, qa;
    for (const auto& r : rows) (r.driver == "rate" ? ra : qa).push_back({r.cpu, r.rms, r.mx});
    std::string body = swelldem::report::datablock("rate", ra) + swelldem::report::datablock("qs", qa);
    body +=
        "set logscale xy\nset grid\nset key top right\n"
        "set xlabel 'swelling-phase CPU time (s)'\nset ylabel 'error of dh/h0(x) vs reference'\n"
        "set title 'F = 0.5 N, default packing: run time against error'\n"
        "plot $rate using 1:2 with linespoints lw 2 pt 7 title 'rate driver, RMS', "
        "$rate using 1:3 with linespoints dt 2 pt 6 title 'rate driver, max', "
        "$qs using 1:2 with points pt 5 ps 1.5 title 'quasi-static, RMS', "
        "$qs using 1:3 with points pt 4 ps 1.5 title 'quasi-static, max', "
        "1e-3 with lines lc rgb 'gray' title 'RMS target 1e-3'\n";
    const std::filesystem::path png = kBenchDir / "results" / "error_F0.5N.png";
    swelldem::report::render(png, body);
    std::printf("written %s\n", png.string().c_str());
  }
}

// The time step re-estimated as the particles soften (dt = dt_safety sqrt(m_min / k_n,max) every
// step) against the same driver with dt fixed at its value at the start of swelling (the stiffest
// state: what a fixed-step code must use for the whole run). The quasi-static driver relaxes for
// a physical time, so a longer step means fewer steps; the rate driver's step count is fixed by
// definition (x follows the step count), so there the re-estimate changes the simulated time, not
// the cost. Error of each against the stored F = 0.5 N reference.
void dt_estimate() {
  const Curve ref = read_curve(kBenchDir / "reference" / "F0.5N.csv");
  Scene base;
  base.force = 0.5;
  const Prepared p = prepare(base);
  const double dt0 = p.o->engine.dt();
  std::printf("time step at the start of swelling: %.4g s (F = 0.5 N, default packing)\n", dt0);
  for (double tol : {1e-4, 1e-5}) {
    const Scene q = quasi_static(base, tol, base.qs_max_growth);
    const Swell a = swell(p, q);
    Prepared fixed{std::make_unique<Oedometer>(*p.o), p.cpu_s, p.wall_s, p.steps};
    fixed.o->engine.set_dt_fixed(dt0);
    const Swell b = swell(fixed, q);
    double mxa = 0, mxb = 0, mxab = 0;
    const double ra = rms_error(a.c, ref, &mxa), rb = rms_error(b.c, ref, &mxb), rab = rms_error(b.c, a.c, &mxab);
    std::printf("  quasi_static qs_tolerance=%g: re-estimated %ld steps %.2f s CPU (RMS vs reference %.3g) | fixed dt "
                "%ld steps %.2f s CPU (RMS %.3g) | speed-up %.2fx in steps, %.2fx in CPU; curves differ by RMS %.3g\n",
                tol, a.steps, a.cpu_s, ra, b.steps, b.cpu_s, rb, double(b.steps) / double(a.steps), b.cpu_s / a.cpu_s,
                rab);
  }
}

// ---- many seeds, run in parts (issue 6, F = 0.5 N): one file per seed, then the statistics ----
//
// `dem_bench seeds F first last` prepares seeds first..last one after the other; for each it runs
// the reference (quasi-static at the reference settings) and every setting of seed_settings() on
// the same prepared packing and writes bench/results/seeds_F<F>N/seed_<k>.csv (x, the reference
// and each setting on the reference's x grid) and seed_<k>_cpu.csv (setting, swelling steps, CPU
// seconds, unconverged increments). Seeds can run in separate processes (one per core); a seed
// is written only when it is complete, so an interrupted run loses at most the seed in progress.
// A seed already written gets only the settings it lacks (added to seed_settings() later);
// `dem_bench seeds_add F first last` does only that, for the seeds already written.
// `dem_bench seeds_stats F` reads every complete seed in that folder and compares, per setting,
// the seed mean with the reference's seed mean (paired: the same packings), with the standard
// error of that difference beside it (the noise floor of the comparison).
struct NamedSetting {
  std::string driver, setting;
  Scene s;
};
std::vector<NamedSetting> seed_settings(const Scene& base) {
  std::vector<NamedSetting> v;
  for (long n : {100000L, 200000L, 400000L, 800000L}) v.push_back({"rate", fmt::format("steps={}", n), rate(base, n)});
  for (double tol : {1e-2, 1e-3, 1e-4, 1e-5})
    v.push_back({"quasi_static", fmt::format("qs_tolerance={:g}", tol), quasi_static(base, tol, base.qs_max_growth)});
  // Cheaper quasi-static settings (added after the first study: a seed's file gets the columns it lacks).
  // Setting names are CSV column names: no commas.
  v.push_back({"quasi_static", "qs_tolerance=0.003", quasi_static(base, 3e-3, base.qs_max_growth)});
  Scene coarse = quasi_static(base, 1e-3, base.qs_max_growth);
  coarse.curve_points = 50;  // increments twice as large
  v.push_back({"quasi_static", "qs_tolerance=0.001 points=50", coarse});
  Scene adaptive = quasi_static(base, 1e-3, base.qs_max_growth);
  adaptive.qs_curve_tolerance = 1e-3;  // large increments where the curve is straight
  v.push_back({"quasi_static", "qs_tolerance=0.001 curve_tol=1e-3", adaptive});
  // Session 3: the cheap end of both drivers. The rate driver below 1e5 steps, and the
  // quasi-static driver at its cost floor (a relaxation is checked every 100 steps, so an
  // increment costs at least 100 steps: 100 points cost >= 1e4 steps, 25 points >= 2.5e3).
  for (long n : {12500L, 25000L, 50000L}) v.push_back({"rate", fmt::format("steps={}", n), rate(base, n)});
  v.push_back({"quasi_static", "qs_tolerance=0.1", quasi_static(base, 1e-1, base.qs_max_growth)});
  Scene coarse25 = quasi_static(base, 1e-2, base.qs_max_growth);
  coarse25.curve_points = 25;
  v.push_back({"quasi_static", "qs_tolerance=0.01 points=25", coarse25});
  // Where the rate driver crosses 1e-3 (between 5e4 and 1e5 steps at 163 seeds), and the
  // quasi-static driver's floor: larger increments still need ~5e3-7e3 steps of relaxation in all.
  v.push_back({"rate", "steps=70000", rate(base, 70000)});
  v.push_back({"rate", "steps=6250", rate(base, 6250)});  // the cheapest: at 5 N, 12500 steps still meet 1e-3
  Scene coarse25g = coarse25;
  coarse25g.qs_max_growth = 1.0;
  v.push_back({"quasi_static", "qs_tolerance=0.01 points=25 growth=1", coarse25g});
  Scene coarse10 = coarse25;
  coarse10.curve_points = 10;
  v.push_back({"quasi_static", "qs_tolerance=0.01 points=10", coarse10});
  // Session 4: a relaxation ends within 10 steps of meeting its criterion (qs_check_every = 10)
  // instead of at the next multiple of 100; and a heavier damping in the relaxations only
  // (qs_local_damping = 0.5; the packing is prepared at the scene's 0.3 either way).
  auto checked = [](Scene q, double damping) {
    q.qs_check_every = 10;
    q.qs_local_damping = damping;
    return q;
  };
  v.push_back({"quasi_static", "qs_tolerance=0.01 points=25 check=10", checked(coarse25, -1)});
  v.push_back({"quasi_static", "qs_tolerance=0.01 check=10", checked(quasi_static(base, 1e-2, base.qs_max_growth), -1)});
  v.push_back({"quasi_static", "qs_tolerance=0.003 check=10", checked(quasi_static(base, 3e-3, base.qs_max_growth), -1)});
  v.push_back({"quasi_static", "qs_tolerance=0.01 points=25 check=10 damping=0.5", checked(coarse25, 0.5)});
  v.push_back({"quasi_static", "qs_tolerance=0.003 check=10 damping=0.5",
               checked(quasi_static(base, 3e-3, base.qs_max_growth), 0.5)});
  return v;
}
// The settings that cost more than the rate driver at 1e5 steps (rate above 1e5 steps, quasi-static
// tighter than 1e-3): `seeds F first last cheap` leaves them out, to extend the study where the
// cheap settings need more seeds; a later run without `cheap` fills them in.
bool costly(const NamedSetting& st) {
  return st.driver == "rate" ? st.s.steps > 100000 : st.s.qs_tolerance < 1e-3;
}
std::filesystem::path seeds_dir(double force) { return kBenchDir / "results" / fmt::format("seeds_F{:g}N", force); }

// Runs, for seeds first..last, whatever the seed's files lack: the reference and every setting for
// a new seed; only the missing settings (on the re-prepared, bitwise identical packing) for a seed
// written before a setting was added.
void seeds_run(double force, int first, int last, bool only_existing, bool cheap_only) {
  Scene base;
  base.force = force;
  const auto settings = seed_settings(base);
  const std::filesystem::path dir = seeds_dir(force);
  std::filesystem::create_directories(dir);
  for (int seed = first; seed <= last; ++seed) {
    const auto curves_path = dir / fmt::format("seed_{}.csv", seed), cpu_path = dir / fmt::format("seed_{}_cpu.csv", seed);
    const auto stopped_path = dir / fmt::format("seed_{}_stopped.txt", seed);
    if (std::filesystem::exists(stopped_path)) continue;  // a guard stopped one of its runs: deterministic, not retried
    // What is there: columns of the curve file (x, reference, settings...) and rows of the CPU file.
    std::vector<std::string> names;
    std::vector<std::vector<std::string>> columns;  // as written, one vector of cells per column
    std::string cpu;
    const bool have = std::filesystem::exists(cpu_path);
    if (only_existing && !have) continue;  // another process may be working on it
    if (have) {
      const swelldem::io::Table t = swelldem::io::read_csv(curves_path.string());
      names = t.header;
      columns.assign(names.size(), {});
      for (const auto& row : t.rows)
        for (std::size_t c = 0; c < row.size(); ++c) columns[c].push_back(row[c]);
      std::ifstream in(cpu_path);
      cpu.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::vector<const NamedSetting*> missing;
    for (const auto& st : settings)
      if (std::find(names.begin(), names.end(), st.setting) == names.end() && !(cheap_only && costly(st)))
        missing.push_back(&st);
    if (missing.empty()) continue;
    Scene b = base;
    b.seed = static_cast<std::uint64_t>(seed);
    std::string running = "preparation";
    try {
      const Prepared p = prepare(b);
      std::vector<double> grid;
      std::printf("seed %d: preparation %.1f s", seed, p.cpu_s);
      if (!have) {
        running = "reference";
        const Swell ref = swell(p, quasi_static(b, kRefTol, kRefGrowth));
        cpu = "setting,swelling_steps,cpu_s,unconverged\n";
        cpu += fmt::format("preparation,{},{:.4g},0\n", p.steps, p.cpu_s);
        cpu += fmt::format("reference,{},{:.4g},{}\n", ref.steps, ref.cpu_s, ref.unconverged);
        names = {"x", "reference"};
        columns.assign(2, {});
        for (std::size_t i = 0; i < ref.c.x.size(); ++i) {
          columns[0].push_back(fmt::format("{:.10g}", ref.c.x[i]));
          columns[1].push_back(fmt::format("{:.10g}", ref.c.y[i]));
        }
        std::printf(", reference %.1f s CPU (%ld unconverged)", ref.cpu_s, ref.unconverged);
      }
      for (const auto& cell : columns[0]) grid.push_back(std::stod(cell));
      for (const NamedSetting* st : missing) {
        Scene q = st->s;
        q.seed = b.seed;
        running = st->setting;
        const Swell w = swell(p, q);
        names.push_back(st->setting);
        columns.emplace_back();
        for (double x : grid)
          columns.back().push_back(x <= w.c.x.back() * (1 + 1e-12) ? fmt::format("{:.10g}", interp(w.c, x)) : "nan");
        cpu += fmt::format("{},{},{:.4g},{}\n", st->setting, w.steps, w.cpu_s, w.unconverged);
        std::printf(" | %s %.1f s", st->setting.c_str(), w.cpu_s);
      }
      std::printf("\n");
      std::string csv;
      for (std::size_t c = 0; c < names.size(); ++c) csv += (c ? "," : "") + names[c];
      csv += "\n";
      for (std::size_t i = 0; i < grid.size(); ++i) {
        for (std::size_t c = 0; c < names.size(); ++c) csv += (c ? "," : "") + columns[c][i];
        csv += "\n";
      }
      // The CPU file last: its presence marks the seed complete.
      swelldem::io::write_file_atomic(curves_path, csv);
      swelldem::io::write_file_atomic(cpu_path, cpu);
    } catch (const GuardStop& stop) {
      // The seed leaves the study (a packing whose runs do not all complete has no paired
      // comparison); what stopped it is kept beside the seed files and listed by seeds_stats.
      std::printf("\nseed %d: %s stopped by a guard: %s\n", seed, running.c_str(), stop.what());
      swelldem::io::write_file_atomic(stopped_path, fmt::format("{}: {}\n", running, stop.what()));
    }
  }
}

void seeds_stats(double force, int last_seed) {
  Scene base;
  base.force = force;
  const auto settings = seed_settings(base);
  const std::filesystem::path dir = seeds_dir(force);
  std::vector<int> seeds;
  std::vector<std::string> stopped;
  for (int k = 1; k <= std::min(last_seed, 100000); ++k) {
    if (std::filesystem::exists(dir / fmt::format("seed_{}_cpu.csv", k))) {
      seeds.push_back(k);
    } else if (const auto stop = dir / fmt::format("seed_{}_stopped.txt", k); std::filesystem::exists(stop)) {
      std::ifstream in(stop);
      std::string line;
      std::getline(in, line);
      stopped.push_back(fmt::format("seed {}: {}", k, line.substr(0, line.find(". Likely cause"))));
    } else if (k > 1000) {
      break;
    }
  }
  if (seeds.size() < 2) {
    std::printf("%s: fewer than 2 complete seeds\n", dir.string().c_str());
    std::exit(2);
  }
  const std::size_t S = settings.size(), n = seeds.size();
  std::vector<double> grid;
  std::vector<std::vector<double>> ref;  // [seed][point]
  struct Run {
    std::size_t seed;  // index into ref
    std::vector<double> y;
    double cpu, steps;
  };
  std::vector<std::vector<Run>> runs(S);  // [setting]: the seeds that have it
  double ref_cpu = 0, prep_cpu = 0;
  long unconverged = 0;
  for (int seed : seeds) {
    const swelldem::io::Table t = swelldem::io::read_csv((dir / fmt::format("seed_{}.csv", seed)).string());
    const swelldem::io::Table c = swelldem::io::read_csv((dir / fmt::format("seed_{}_cpu.csv", seed)).string());
    std::vector<double> r;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      if (ref.empty()) grid.push_back(t.number(i, t.column("x")));
      r.push_back(t.number(i, t.column("reference")));
    }
    ref.push_back(r);
    auto cpu_row = [&](const std::string& name) -> long {
      for (std::size_t i = 0; i < c.rows.size(); ++i)
        if (c.rows[i][0] == name) return long(i);
      return -1;
    };
    prep_cpu += c.number(std::size_t(cpu_row("preparation")), c.column("cpu_s"));
    ref_cpu += c.number(std::size_t(cpu_row("reference")), c.column("cpu_s"));
    unconverged += long(c.number(std::size_t(cpu_row("reference")), c.column("unconverged")));
    for (std::size_t k = 0; k < S; ++k) {
      const int col = t.column(settings[k].setting);
      const long row = cpu_row(settings[k].setting);
      if (col < 0 || row < 0) continue;  // a setting added after this seed was run
      Run run{ref.size() - 1, {}, c.number(std::size_t(row), c.column("cpu_s")),
              c.number(std::size_t(row), c.column("swelling_steps"))};
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        const std::string& cell = t.rows[i][static_cast<std::size_t>(col)];
        run.y.push_back(cell == "nan" ? std::nan("") : t.number(i, col));
      }
      runs[k].push_back(std::move(run));
    }
  }
  const double ns = static_cast<double>(n);
  const std::size_t m = grid.size();
  // Reference: seed mean and seed-to-seed SD at every x; the scatter is the RMS over x of the SD.
  double sd2 = 0;
  std::vector<double> ref_mean(m, 0.0), ref_sd(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    for (const auto& r : ref) ref_mean[i] += r[i] / ns;
    double v = 0;
    for (const auto& r : ref) v += (r[i] - ref_mean[i]) * (r[i] - ref_mean[i]);
    ref_sd[i] = std::sqrt(v / (ns - 1));
    sd2 += v / (ns - 1);
  }
  const double scatter = std::sqrt(sd2 / static_cast<double>(m));
  {  // The seed-mean reference: x, mean, seed-to-seed SD, standard error of the mean.
    std::string csv = "x,dh_h0_mean,dh_h0_sd,dh_h0_se\n";
    for (std::size_t i = 0; i < m; ++i)
      csv += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g}\n", grid[i], ref_mean[i], ref_sd[i], ref_sd[i] / std::sqrt(ns));
    const auto out = kBenchDir / "reference" / fmt::format("F{:g}N_seeds_mean.csv", force);
    swelldem::io::write_file_atomic(out, csv);
    std::printf("written %s (%zu seeds)\n", out.string().c_str(), n);
  }
  std::printf("F = %g N, %zu seeds (%d..%d), reference quasi_static qs_tolerance=%g qs_max_growth=%g: %.1f s CPU per "
              "seed, %ld unconverged increments in all; preparation %.1f s per seed\n",
              force, n, seeds.front(), seeds.back(), kRefTol, kRefGrowth, ref_cpu / ns, unconverged, prep_cpu / ns);
  for (const auto& why : stopped) std::printf("left out, a run stopped by a guard: %s\n", why.c_str());
  std::printf("seed-to-seed scatter of the reference (RMS over x of the SD): %.3g; standard error of its mean: %.3g\n",
              scatter, scatter / std::sqrt(ns));
  std::printf("error = seed mean of (setting - reference), paired over the same packings, RMS and max over x;\n"
              "noise = RMS over x of its standard error; systematic = sqrt(max(0, error^2 - noise^2)), the error\n"
              "with the seed sampling's share removed (E[error^2] = systematic^2 + noise^2)\n");
  std::printf("sys_lo, sys_hi = one-sided 95 %% bounds on the systematic error (bootstrap over the seeds)\n");
  std::printf("%-13s %-33s %6s %11s %10s %10s %10s %10s %11s %9s %9s %12s\n", "driver", "setting", "seeds",
              "steps/seed", "cpu_s/seed", "rms_err", "max_err", "noise", "systematic", "sys_lo", "sys_hi",
              "rms_per_seed");
  std::string res = "driver,setting,seeds,swelling_steps_per_seed,cpu_s_per_seed,rms_err_mean,max_err_mean,"
                    "noise_rms,systematic_rms,systematic_lo95,systematic_hi95,rms_err_per_seed,ref_scatter_rms_sd\n";
  struct Out {
    double cpu, rms, noise, systematic, lo, hi;  // lo, hi: one-sided 95 % bounds on the systematic error
    bool ok;
  };
  std::vector<Out> outs(S, Out{0, 0, 0, 0, 0, 0, false});
  // Rows by driver, then by cost (settings added later come last in seed_settings()).
  std::vector<std::size_t> order(S);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto mean_steps = [&](std::size_t k) {
    double st = 0;
    for (const auto& run : runs[k]) st += run.steps;
    return runs[k].empty() ? 0.0 : st / static_cast<double>(runs[k].size());
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (settings[a].driver != settings[b].driver) return settings[a].driver == "rate";
    return mean_steps(a) < mean_steps(b);
  });
  // error^2 and noise^2 (means over the used x) of the seed mean of (setting - reference) over a
  // sample of runs, and the largest |seed mean|; systematic^2 = error^2 - noise^2 is unbiased for
  // the squared RMS bias.
  struct Moments {
    double e2 = 0, n2 = 0, max_abs = 0;
  };
  auto moments = [&](const std::vector<const Run*>& sample, const std::vector<char>& use) {
    const double nk = static_cast<double>(sample.size());
    Moments mo;
    double used = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (!use[i]) continue;
      double mean = 0, v = 0;
      for (const Run* run : sample) mean += (run->y[i] - ref[run->seed][i]) / nk;
      for (const Run* run : sample) v += std::pow(run->y[i] - ref[run->seed][i] - mean, 2);
      mo.e2 += mean * mean;
      mo.n2 += v / (nk - 1) / nk;
      mo.max_abs = std::max(mo.max_abs, std::abs(mean));
      ++used;
    }
    mo.e2 /= used;
    mo.n2 /= used;
    return mo;
  };
  // One-sided 95 % bounds on the systematic error: the 5th and 95th percentiles of systematic^2
  // over bootstrap resamples of the seeds (the seeds are the independent units; the resampling keeps
  // each seed's whole curve, so the correlation over x is kept). Fixed RNG seed: reproducible.
  constexpr int kBootstrap = 2000;
  for (std::size_t k : order) {
    std::mt19937_64 rng(20261216);  // the same draws for every setting: equal data, equal bounds
    const auto& R = runs[k];
    const double nk = static_cast<double>(R.size());
    if (R.size() < 2) continue;
    std::vector<char> use(m, 1);  // x where every run has a value (a curve may end early: flagged)
    for (std::size_t i = 0; i < m; ++i)
      for (const auto& run : R) use[i] = use[i] && std::isfinite(run.y[i]);
    const auto used = static_cast<std::size_t>(std::count(use.begin(), use.end(), 1));
    std::vector<const Run*> all;
    for (const auto& run : R) all.push_back(&run);
    const Moments mo = moments(all, use);
    const double e2 = mo.e2, n2 = mo.n2, mx = mo.max_abs;
    double per_seed = 0, cpu = 0, steps = 0;
    for (const auto& run : R) {
      double sj = 0;
      for (std::size_t i = 0; i < m; ++i)
        if (use[i]) sj += std::pow(run.y[i] - ref[run.seed][i], 2);
      per_seed += std::sqrt(sj / static_cast<double>(used)) / nk;
      cpu += run.cpu / nk;
      steps += run.steps / nk;
    }
    const double rms = std::sqrt(e2), noise = std::sqrt(n2);
    const double systematic = std::sqrt(std::max(0.0, e2 - n2));
    std::vector<double> boot(kBootstrap);
    std::uniform_int_distribution<std::size_t> pick(0, R.size() - 1);
    std::vector<const Run*> sample(R.size());
    for (double& bsq : boot) {
      for (auto& r : sample) r = all[pick(rng)];
      const Moments b = moments(sample, use);
      bsq = b.e2 - b.n2;
    }
    std::sort(boot.begin(), boot.end());
    const double lo = std::sqrt(std::max(0.0, boot[kBootstrap / 20]));
    const double hi = std::sqrt(std::max(0.0, boot[kBootstrap - kBootstrap / 20 - 1]));
    outs[k] = {cpu, rms, noise, systematic, lo, hi, true};
    std::printf("%-13s %-33s %6zu %11.0f %10.2f %10.3g %10.3g %10.3g %11.3g %9.3g %9.3g %12.3g%s\n",
                settings[k].driver.c_str(), settings[k].setting.c_str(), R.size(), steps, cpu, rms, mx, noise,
                systematic, lo, hi, per_seed, used < m ? " (curve short)" : "");
    res += fmt::format("{},\"{}\",{},{:.0f},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g}\n",
                       settings[k].driver, settings[k].setting, R.size(), steps, cpu, rms, mx, noise, systematic, lo,
                       hi, per_seed, scatter);
  }
  // Verdict on the 0.5 N target (RMS error <= 1e-3; the fastest setting against the rate driver at
  // the same error). A setting meets 1e-3 when the upper 95 % bound of its systematic error is
  // <= 1e-3 and exceeds it when the lower bound is > 1e-3; otherwise it is unresolved.
  const double target = 1e-3;
  auto cheapest = [&](auto&& pred) {
    int best = -1;
    for (std::size_t k = 0; k < S; ++k)
      if (outs[k].ok && pred(k) && (best < 0 || outs[k].cpu < outs[std::size_t(best)].cpu)) best = int(k);
    return best;
  };
  auto is_rate = [&](std::size_t k) { return settings[k].driver == "rate"; };
  const int cheapest_rate = cheapest(is_rate);
  auto bound = [&](int k) {
    return k == cheapest_rate ? " (the cheapest rate setting tested: the speed-up is an upper bound)" : "";
  };
  auto name = [&](int k) { return settings[std::size_t(k)].setting.c_str(); };
  auto line = [&](int k) {
    const Out& o = outs[std::size_t(k)];
    return fmt::format("{} ({:.2f} s CPU per seed; systematic {:.3g}, 95 % bounds {:.3g}-{:.3g})", name(k), o.cpu,
                       o.systematic, o.lo, o.hi);
  };
  const int best_point = cheapest([&](std::size_t k) { return outs[k].systematic <= target; });
  const int best_point_rate = cheapest([&](std::size_t k) { return is_rate(k) && outs[k].systematic <= target; });
  if (best_point >= 0 && best_point_rate >= 0)
    std::printf("point estimates: fastest setting with a systematic error <= %g: %s; fastest rate setting with it: %s; "
                "speed-up %.1fx%s\n",
                target, line(best_point).c_str(), line(best_point_rate).c_str(),
                outs[std::size_t(best_point_rate)].cpu / outs[std::size_t(best_point)].cpu, bound(best_point_rate));
  const int best = cheapest([&](std::size_t k) { return outs[k].hi <= target; });
  if (best < 0) {
    std::printf("no setting meets %g at 95 %% (upper bound of the systematic error <= %g)\n", target, target);
  } else {
    const Out& b = outs[std::size_t(best)];
    std::printf("fastest setting that meets %g at 95 %%: %s\n", target, line(best).c_str());
    // Against the rate driver at the same error: its cheapest setting not shown to exceed the target
    // (the smaller speed-up) and its cheapest setting shown to meet it. The rate settings are a grid
    // (factors of about 2), so the crossing lies between a listed setting and the next cheaper one.
    const int rate_lo = cheapest([&](std::size_t k) { return is_rate(k) && !(outs[k].lo > target); });
    const int rate_hi = cheapest([&](std::size_t k) { return is_rate(k) && outs[k].hi <= target; });
    if (rate_lo >= 0) {
      const Out& r = outs[std::size_t(rate_lo)];
      std::printf("the cheapest rate setting not shown to exceed %g: %s: speed-up %.1fx (swelling phase), "
                  "%.1fx with the preparation (%.2f s) on both sides%s\n",
                  target, line(rate_lo).c_str(), r.cpu / b.cpu, (r.cpu + prep_cpu / ns) / (b.cpu + prep_cpu / ns),
                  prep_cpu / ns, bound(rate_lo));
    }
    if (rate_hi >= 0)
      std::printf("the cheapest rate setting that meets %g at 95 %%: %s: speed-up %.1fx\n", target, line(rate_hi).c_str(),
                  outs[std::size_t(rate_hi)].cpu / b.cpu);
    else
      std::printf("no rate setting meets %g at 95 %%\n", target);
  }
  // The 5 N criterion of issue 6: seed mean within the seed-to-seed scatter (SD) of the reference.
  int fast_in = -1, rate_in = -1, rate_default = -1;
  for (std::size_t k = 0; k < S; ++k) {
    if (!outs[k].ok) continue;
    if (settings[k].setting == "steps=800000") rate_default = int(k);
    if (!(outs[k].rms <= scatter)) continue;
    if (fast_in < 0 || outs[k].cpu < outs[std::size_t(fast_in)].cpu) fast_in = int(k);
    if (settings[k].driver == "rate" && (rate_in < 0 || outs[k].cpu < outs[std::size_t(rate_in)].cpu)) rate_in = int(k);
  }
  if (fast_in >= 0) {
    const auto& f = outs[std::size_t(fast_in)];
    std::printf("fastest setting whose seed mean is within the seed-to-seed scatter (%.3g): %s, %.2f s CPU per seed",
                scatter, settings[std::size_t(fast_in)].setting.c_str(), f.cpu);
    if (rate_default >= 0)
      std::printf("; %.1fx faster than the rate driver at its default 8e5 steps", outs[std::size_t(rate_default)].cpu / f.cpu);
    if (rate_in >= 0)
      std::printf(", %.1fx faster than the cheapest rate setting within the scatter (%s)%s",
                  outs[std::size_t(rate_in)].cpu / f.cpu, settings[std::size_t(rate_in)].setting.c_str(), bound(rate_in));
    std::printf("\n");
  }
  const std::filesystem::path rp = kBenchDir / "results" / fmt::format("error_F{:g}N_seeds.csv", force);
  swelldem::io::write_file_atomic(rp, res);
  std::printf("written %s\n", rp.string().c_str());
  if (swelldem::report::gnuplot_available()) {
    std::vector<std::vector<double>> ra, qa;
    for (std::size_t k = 0; k < S; ++k)
      if (outs[k].ok)
        (settings[k].driver == "rate" ? ra : qa)
            .push_back({outs[k].cpu, outs[k].rms, outs[k].noise, outs[k].systematic, outs[k].hi});
    std::sort(ra.begin(), ra.end());  // by CPU time: the rate line is drawn in order of cost
    std::sort(qa.begin(), qa.end());
    std::string body = swelldem::report::datablock("rate", ra) + swelldem::report::datablock("qs", qa);
    body += fmt::format(
        "set logscale xy\nset grid\nset key top right\nset yrange [1e-5:1e-1]\n"
        "set xlabel 'swelling-phase CPU time per seed (s)'\nset ylabel 'error of the seed mean of dh/h0(x) (RMS over x)'\n"
        "set title 'F = {:g} N, {} seeds: run time against error (paired with the reference)'\n"
        "plot $rate using 1:2 with linespoints lw 2 pt 7 title 'rate driver, error', "
        "$qs using 1:2 with points pt 5 ps 1.5 title 'quasi-static driver, error', "
        "$rate using 1:4 with linespoints dt 2 pt 6 title 'rate driver, systematic', "
        "$qs using 1:4 with points pt 4 ps 1.5 title 'quasi-static driver, systematic', "
        "$rate using 1:5 with linespoints dt 3 pt 2 lc rgb '#c00000' title 'rate driver, 95 % upper bound of systematic', "
        "$qs using 1:5 with points pt 1 ps 1.5 lc rgb '#c00000' title 'quasi-static driver, 95 % upper bound', "
        "$rate using 1:3 with lines dt 2 lw 2 lc rgb '#808080' title 'noise (standard error)', "
        "1e-3 with lines lc rgb 'black' title 'target 1e-3'\n",
        force, n);
    const std::filesystem::path png = kBenchDir / "results" / fmt::format("error_F{:g}N_seeds.png", force);
    swelldem::report::render(png, body);
    std::printf("written %s\n", png.string().c_str());
  }
}

// The driver's increments (x_end / 25, split by the growth cap qs_max_growth = 0.5, as
// QuasiStaticDriver does), each relaxed for a fixed 2 000 steps and sampled every 20: where the
// unbalanced-force ratio first falls below 1e-2, and where the plate is then.
void relax_trace(double force, int increments) {
  Scene s;
  s.force = force;
  const Prepared p = prepare(s);
  Oedometer& o = *p.o;
  Engine& e = o.engine;
  const double x_end = s.x_end_fraction * s.x_max, dx0 = x_end / 25;
  std::printf("F = %g N, seed %llu: each increment relaxed for 2000 steps; ub = unbalanced-force ratio, rise = "
              "plate rise since the growth / h0, KE/E = kinetic / normal elastic energy\n",
              force, static_cast<unsigned long long>(s.seed));
  double x = 0;
  for (int inc = 1; inc <= increments; ++inc) {
    x += o.capped_increment(x, dx0);
    o.growth.apply(e, x);
    const double y0 = e.plate().y;
    std::printf("increment %d: x = %.4f\n  %6s %10s %11s %10s\n", inc, x, "step", "ub", "rise", "KE/E");
    long first = -1;
    for (long k = 1; k <= 2000; ++k) {
      e.step();
      if (k % 10 != 0) continue;
      const Measures m = e.measure();
      if (first < 0 && m.unbalanced_force < 1e-2) first = k;
      if (k % 20 == 0 && (k <= 400 || k % 200 == 0))
        std::printf("  %6ld %10.3g %11.4e %10.3g\n", k, m.unbalanced_force, (e.plate().y - y0) / o.h0,
                    m.kinetic_energy / e.normal_elastic_energy());
    }
    std::printf("  ub < 1e-2 first at step %ld (checked every 10); rise after 2000 steps %.4e\n", first,
                (e.plate().y - y0) / o.h0);
  }
}

}  // namespace

int main(int argc, char** argv) try {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line by line, also into a log file
  const std::string mode = argc > 1 ? argv[1] : "all";
  const long steps = argc > 2 ? std::atol(argv[2]) : 0;
  if (mode == "throughput" || mode == "all") throughput(steps > 0 ? steps : 100000);
  if (mode == "convergence" || mode == "all") convergence(steps);
  if (mode == "reference") reference();
  if (mode == "error") error_stored();
  if (mode == "seeds" || mode == "seeds_add")
    seeds_run(argc > 2 ? std::atof(argv[2]) : 0.5, argc > 3 ? std::atoi(argv[3]) : 1, argc > 4 ? std::atoi(argv[4]) : 5,
              mode == "seeds_add", argc > 5 && std::string(argv[5]) == "cheap");
  if (mode == "seeds_stats") seeds_stats(argc > 2 ? std::atof(argv[2]) : 0.5, argc > 3 ? std::atoi(argv[3]) : 100000);
  if (mode == "kernels") kernels(steps > 0 ? steps : 20000);
  if (mode == "dt") dt_estimate();
  if (mode == "relax_trace") relax_trace(argc > 2 ? std::atof(argv[2]) : 0.5, argc > 3 ? std::atoi(argv[3]) : 6);
  return 0;
} catch (const GuardStop& stop) {
  std::printf("run stopped: %s\n", stop.what());
  return 1;
}
