// DEM benchmarks (issue 4 targets; plain executable, not a test).
//
//   dem_bench throughput [steps]   default 407-particle scene, one thread: deposition and loading
//                                  at F = 0.5 N, then `steps` (default 100000) swelling steps of the
//                                  rate driver (step + growth hook + guards), timed alone.
//                                  Prints particle-steps/s (target >= 2e7).
//   dem_bench error [ref_steps]    run time against error at F = 0.5 N (issue 6, first version, one
//                                  packing): reference = rate driver with ref_steps (default 3.2e6)
//                                  swelling steps; then the rate driver at 1e5 ... 1.6e6 steps and the
//                                  quasi-static driver at several tolerances: wall time, max and RMS
//                                  error of dh/h0(x) against the reference.
//   dem_bench kernels [steps]      what a scene pays for (issue 6 item 4, first measurements): the
//                                  swelling-phase step cost of the general kernel, of the same packing
//                                  with mu = 0 (frictionless kernel: no tangential history) and with
//                                  x held fixed (no radius/stiffness update).
//   dem_bench convergence [steps]  full default runs at F = 0.5 N with `steps` (default: the scene's)
//                                  and 2 x steps swelling steps: wall time of each (target < 30 s for
//                                  the first) and the max / RMS difference of dh/h0(x) between them.
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "swelldem/dem/drivers.hpp"
#include "swelldem/dem/simulation.hpp"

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

void kernels(long steps) {
  Scene s;
  s.force = 0.5;
  auto prepared = build_oedometer(s);
  deposit(*prepared);
  load_plate(*prepared);
  prepared->phase = "swelling";
  const swelldem::GrowthLaw law(s.x_max, static_cast<double>(steps) / std::log(100.0));
  auto time_it = [&](const char* what, bool frictionless, bool grow) {
    Oedometer o = *prepared;  // the same packing for every variant
    if (frictionless) o.engine.set_friction(0.0, 0.0);
    const double c0 = cpu_seconds();
    for (long k = 1; k <= steps; ++k) {
      o.engine.step();
      if (grow) o.growth.apply(o.engine, law.x(static_cast<double>(k)));
      o.check_guards(k % 100 == 0);
    }
    const double c = cpu_seconds() - c0;
    std::printf("  %-34s %8.2f us/step  %10.4g particle-steps/s\n", what, 1e6 * c / steps,
                steps * static_cast<double>(s.n_particles) / c);
    return c;
  };
  std::printf("kernel variants, default packing at F = 0.5 N, %ld steps each (CPU time)\n", steps);
  const double general = time_it("general (friction, growth)", false, true);
  const double mu0 = time_it("mu = 0 (frictionless kernel)", true, true);
  const double fixed = time_it("x fixed (no growth update)", false, false);
  std::printf("  speed-up: mu = 0 %.2fx, x fixed %.2fx\n", general / mu0, general / fixed);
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

Curve run_curve(const Scene& s, double* wall, long* steps) {
  const RunResult r = run_oedometer(s, RunOptions{});
  if (!r.complete) {
    std::printf("run stopped: %s\n", r.stop_message.c_str());
    std::exit(1);
  }
  Curve c;
  for (const auto& p : r.curve) {
    c.x.push_back(p.x);
    c.y.push_back(p.dh_h0);
  }
  *wall = r.wall_s;
  *steps = r.steps;
  return c;
}

void error_table(long ref_steps) {
  Scene base;
  base.force = 0.5;
  Scene ref_scene = base;
  ref_scene.steps = ref_steps > 0 ? ref_steps : 3200000;
  double wall = 0;
  long steps = 0;
  const Curve ref = run_curve(ref_scene, &wall, &steps);
  std::printf("reference: rate driver, %ld swelling steps (%ld in all), %.1f s\n", ref_scene.steps, steps, wall);
  std::printf("%-14s %-22s %10s %9s %10s %10s\n", "driver", "setting", "steps", "wall_s", "max_err", "rms_err");
  for (long n : {100000L, 200000L, 400000L, 800000L, 1600000L}) {
    Scene q = base;
    q.steps = n;
    const Curve c = run_curve(q, &wall, &steps);
    double mx = 0;
    const double rms = rms_error(c, ref, &mx);
    std::printf("%-14s steps=%-16ld %10ld %9.2f %10.3g %10.3g\n", "rate", n, steps, wall, mx, rms);
  }
  for (double tol : {1e-2, 1e-3, 1e-4}) {
    Scene q = base;
    q.driver = "quasi_static";
    q.qs_tolerance = tol;
    const Curve c = run_curve(q, &wall, &steps);
    double mx = 0;
    const double rms = rms_error(c, ref, &mx);
    std::printf("%-14s qs_tolerance=%-9.0e %10ld %9.2f %10.3g %10.3g\n", "quasi_static", tol, steps, wall, mx, rms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "all";
  const long steps = argc > 2 ? std::atol(argv[2]) : 0;
  if (mode == "throughput" || mode == "all") throughput(steps > 0 ? steps : 100000);
  if (mode == "convergence" || mode == "all") convergence(steps);
  if (mode == "error") error_table(steps);
  if (mode == "kernels") kernels(steps > 0 ? steps : 50000);
  return 0;
}
