// DEM benchmarks: plain executable, never run by ctest. Each mode answers one question in minutes
// of CPU and prints its table; docs/benchmarks.md records the final figures.
//
//   dem_bench throughput [steps]   default 407-particle scene, one thread: preparation at F = 0.5 N,
//                                  then `steps` (default 100000) swelling steps of the rate driver
//                                  (step + growth hook + guards): particle-steps per CPU second.
//   dem_bench throughput [steps] [copies] [threads]  with copies > 1: the packing tiled side by
//                                  side `copies` times (wider box, force x copies: the same stress).
//   dem_bench scaling [steps]      the throughput at 407, 4 070 and 40 700 particles (the packing
//                                  tiled 1, 10 and 100 times; the first `steps`, default 2000, of a
//                                  100 000-step swelling), one thread: ns per particle-step.
//   dem_bench threads [steps]      1 against 2 threads in one run, the same runs on tiled packings
//                                  of 407 to 40 700 particles: the speed-up and the break-even N.
//   dem_bench lammps_data FILE     writes the prepared packing (F = 0.5 N) and the plate as a row
//                                  of spheres as a LAMMPS data file (bench/peers/run.sh).
//   dem_bench lammps_data FILE 3 [n] [PACKING] [seed]  the 3D cell instead (n grains, default 1000, 16 mm
//                                  cylinder, F = 0.5 N) as a LAMMPS data file in LAMMPS's frame: z up,
//                                  the cylinder's axis x = y = 0 (swelldem's y is LAMMPS's z), one line
//                                  "id type diameter density x y z" per grain (type 1, SI units), the
//                                  box [-D/2, D/2]^2 x [0, 3 h0]; the plate height h0, its mass and F,
//                                  k0 and dt in the title line and on stdout. Two atom types, no
//                                  plate spheres: swell3d.lmp adds its plate as type 2. With PACKING, the same packing
//                                  also as a swelldem packing file (for `swell3d`, `simulate
//                                  --packing`); seed: the packing's seed (default the scene's, 1).
//   dem_bench swell3d PACKING [steps] [reps] [threads]  a stored 3D packing: `reps` (default 3) runs
//                                  of `steps` (default 20000) swelling steps of the rate driver on one
//                                  thread (bench/peers/side3d.sh times LAMMPS on the same particles in
//                                  between): wall us per step and CPU us per grain-step of each. With
//                                  threads = T > 1, each repetition runs on one thread pinned to each
//                                  of cores 0 .. T-1, then on T threads: wall us per step, the speed-up
//                                  against the cores' mean one-thread time and the part reached of
//                                  what the cores could do together; medians and 95 % intervals.
//   dem_bench cell3d [steps] [n ...]  the 3D cell: for each n (default 1000 4000 16000) the
//                                  preparation's wall and CPU time (F = 0.5 N, one thread), then
//                                  `steps` (default 2000) swelling steps of the rate driver with 1
//                                  and with 2 threads: particle-steps per CPU second and ns per
//                                  particle-step (wall clock for the 2-thread speed-up).
//   dem_bench kernels [steps]      what a scene pays for: each specialised kernel against the
//                                  general kernel on the same scene (mu = 0, x unchanged, g = 0, the
//                                  two-particle column), interleaved repetitions, 95 % CI.
//   dem_bench prepare [seeds] [F] [key=value ...]  the preparation: CPU time per packing (seeds
//                                  1..seeds, default 32, F default 0.5 N, scene overrides after),
//                                  and the seed-mean curve (quasi-static driver, qs_tolerance 1e-2,
//                                  25 points) against the stored seed mean of many packings made
//                                  with every body at k0 throughout (bench/reference/F<F>N_seed_mean_qs.csv).
//   dem_bench prepare_ab [seeds] [F] key=value ...  the default preparation against one with the
//                                  overrides on the same seeds: CPU time per packing, and per-packing
//                                  scalars (h0, the curve's mean, its last point) compared by their
//                                  means (Welch's z): a test that correlated curve points cannot fool.
//   dem_bench reload [seeds] [k0_factor] [F]  a packing prepared at the default k0 and F = 0.5 N, used
//                                  at k0_factor x k0 (default 0.909: the fit of the shipped data) and F:
//                                  loaded again from its deposit against a fresh preparation at the
//                                  new values, same seeds: CPU time and the paired seed-mean difference.
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <filesystem>

#include <fmt/format.h>

#include "seed_mean_reference.hpp"
#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/fit/compression.hpp"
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
// Wall time, for runs with several threads (their CPU time adds up).
double wall_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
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

// The loaded packing tiled `copies` times side by side in a box `copies` times wider, under
// `copies` times the force (the same stress): copy c is shifted by c widths; pair histories are
// copied, the side walls' only for the outer copies. At each seam two particles that touched the
// walls may touch each other (their wall overlaps add: small, like any contact).
struct Tiled {
  Scene scene;
  EngineState state;
};
Tiled tiled(const Packing& p, const Scene& s, int copies) {
  Tiled t{s, {}};
  t.scene.width = s.width * copies;
  t.scene.force = s.force * copies;
  t.scene.n_particles = s.n_particles * copies;
  const EngineState& one = p.loaded;
  const std::size_t n = one.particles.size();
  EngineState& st = t.state;
  st.plate = one.plate;
  st.plate.mass *= copies;
  st.plate.load *= copies;
  st.plate.contact_force *= copies;
  st.time = one.time;
  st.steps = one.steps;
  for (int c = 0; c < copies; ++c) {
    const Particles& q = one.particles;
    for (std::size_t i = 0; i < n; ++i) {
      Particles& d = st.particles;
      d.x.push_back(q.x[i] + c * s.width);
      for (auto [to, from] : {std::pair{&d.y, &q.y}, {&d.vx, &q.vx}, {&d.vy, &q.vy}, {&d.omega, &q.omega},
                              {&d.fx, &q.fx}, {&d.fy, &q.fy}, {&d.torque, &q.torque}, {&d.r, &q.r}, {&d.m, &q.m},
                              {&d.inv_m, &q.inv_m}, {&d.inv_I, &q.inv_I}, {&d.k, &q.k}})
        to->push_back((*from)[i]);
    }
    const auto off = static_cast<std::int32_t>(c * static_cast<long>(n));
    for (std::size_t k = 0; k < one.pair_i.size(); ++k) {
      st.pair_i.push_back(one.pair_i[k] + off);
      st.pair_j.push_back(one.pair_j[k] + off);
      st.pair_ft.push_back(one.pair_ft[k]);
    }
    for (std::size_t w = 0; w < 4; ++w)
      for (std::size_t i = 0; i < n; ++i)
        st.wall_ft[w].push_back((w == 0 && c > 0) || (w == 1 && c + 1 < copies) ? 0.0 : one.wall_ft[w][i]);
  }
  return t;
}

// The first `steps` swelling steps of a rate-driver run of `law_steps` steps (step + growth hook +
// guards) on `copies` tiles of the packing with `threads` engine threads: CPU seconds, or wall
// seconds (`wall`; several threads).
double swell_tiled(const Packing& p, const Scene& s, int copies, int threads, long steps, long law_steps,
                   bool wall = false, long* builds = nullptr) {
  Tiled t = tiled(p, s, copies);
  Oedometer o = make_oedometer(t.scene, std::move(t.state), p.cloud_height);
  o.h0 = p.h0;
  o.phase = Phase::swelling;
  o.engine.set_threads(threads);
  o.engine.evaluate_forces();
  const swelldem::GrowthLaw law(s.x_max, static_cast<double>(law_steps) / std::log(100.0));
  const double c0 = wall ? wall_seconds() : cpu_seconds();
  for (long k = 1; k <= steps; ++k) {
    o.engine.step();
    o.growth.apply(o.engine, law.x(static_cast<double>(k)));
    check_guards(o, k % 100 == 0);
  }
  const double seconds = (wall ? wall_seconds() : cpu_seconds()) - c0;
  if (builds) *builds = o.engine.neighbour_builds();
  return seconds;
}

void throughput(long steps, int copies, int threads) {
  Scene s;
  s.force = 0.5;
  const double c0 = cpu_seconds();
  const Packing p = prepare(s);
  const double c_prep = cpu_seconds() - c0;
  if (copies > 1 || threads > 1) {
    long builds = 0;
    const double c = swell_tiled(p, s, copies, threads, steps, steps, threads > 1, &builds);
    const double n = double(s.n_particles) * copies;
    std::printf("DEM throughput, %d tiles of the default packing (%.0f particles, F = %g N), %d thread(s)\n", copies, n,
                s.force * copies, threads);
    std::printf("  swelling    %ld steps: %.3f s, %.4g particle-steps/s, %.2f us/step, %.2f ns/particle-step (builds %ld)\n",
                steps, c, steps * n / c, 1e6 * c / steps, 1e9 * c / (steps * n), builds);
    return;
  }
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

// Cost per particle-step at 1, 10 and 100 tiles of the default packing, one thread: each runs the
// first `steps` steps of the same 100 000-step swelling (the same growth per step), the smaller
// layers repeated to the particle-steps of the largest; three interleaved repetitions, the median.
constexpr long kLawSteps = 100000;
void scaling(long steps) {
  Scene s;
  s.force = 0.5;
  const Packing p = prepare(s);
  const int tiles[] = {1, 10, 100};
  std::vector<double> t[3];
  long builds[3] = {};
  for (int rep = 0; rep < 3; ++rep)
    for (int k = 0; k < 3; ++k) {
      double sum = 0;
      for (int r = 0; r < 100 / tiles[k]; ++r) sum += swell_tiled(p, s, tiles[k], 1, steps, kLawSteps, false, &builds[k]);
      t[k].push_back(sum);
    }
  std::printf("cost per particle-step against N: the default packing tiled (same stress), the first %ld of %ld swelling "
              "steps, %ld particle-steps per measurement, one thread, CPU time, median of 3\n",
              steps, kLawSteps, 100 * steps * s.n_particles);
  double base = 0;
  for (int k = 0; k < 3; ++k) {
    std::sort(t[k].begin(), t[k].end());
    const double n = double(s.n_particles) * tiles[k], runs = 100.0 / tiles[k];
    const double per = 1e9 * t[k][1] / (runs * double(steps) * n);
    if (k == 0) base = per;
    std::printf("  N = %6.0f: %8.2f us/step, %6.2f ns/particle-step (%+.1f %% against N = %d; %ld builds per run)\n", n,
                1e6 * t[k][1] / (runs * double(steps)), per, 100 * (per / base - 1), s.n_particles, builds[k]);
  }
}

// One against two engine threads on tiled packings: the first `steps` steps of the same 100 000-step
// swelling, repeated on the smaller layers, wall time, three interleaved repetitions, the median.
void threads_study(long steps) {
  Scene s;
  s.force = 0.5;
  const Packing p = prepare(s);
  std::printf("engine threads: 1 against 2 in one run, tiled default packing, the first %ld of %ld swelling steps, "
              "wall time, median of 3\n",
              steps, kLawSteps);
  for (int copies : {1, 2, 4, 6, 8, 10, 20, 100}) {
    std::vector<double> one, two;
    const int runs = std::max(1, 20 / copies);
    for (int rep = 0; rep < 3; ++rep) {
      double a = 0, b = 0;
      for (int r = 0; r < runs; ++r) {
        a += swell_tiled(p, s, copies, 1, steps, kLawSteps, true);
        b += swell_tiled(p, s, copies, 2, steps, kLawSteps, true);
      }
      one.push_back(a / runs);
      two.push_back(b / runs);
    }
    std::sort(one.begin(), one.end());
    std::sort(two.begin(), two.end());
    std::printf("  N = %6d: 1 thread %9.2f us/step, 2 threads %9.2f us/step, speed-up %.2fx\n", s.n_particles * copies,
                1e6 * one[1] / steps, 1e6 * two[1] / steps, one[1] / two[1]);
  }
}

// The prepared packing (F = 0.5 N) as a LAMMPS data file (atom_style sphere: id type diameter
// density x y z): particles of type 1; the plate as a row of touching spheres of type 2 whose lower
// faces are at the plate's height, one per d_max of width, the plate's mass shared among them.
void lammps_data(const std::string& file) {
  Scene s;
  s.force = 0.5;
  const Packing p = prepare(s);
  const Particles& q = p.loaded.particles;
  const Oedometer o = swelling_oedometer(p, s);
  const int row = static_cast<int>(std::floor(s.width / s.d_max));
  const double d_row = s.width / row, r_row = 0.5 * d_row;
  const double rho_row = p.loaded.plate.mass / row / swelldem::sphere_mass(1.0, r_row);
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + file);
  std::fprintf(f, "swelldem default packing at F = %g N, seed %llu (dem_bench lammps_data)\n\n%zu atoms\n2 atom types\n\n",
               s.force, static_cast<unsigned long long>(s.seed), q.size() + row);
  std::fprintf(f, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n-0.001 0.001 zlo zhi\n\nAtoms # sphere\n\n", s.width,
               3.0 * p.loaded.plate.y);
  for (std::size_t i = 0; i < q.size(); ++i)
    std::fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g 0\n", i + 1, 2 * q.r[i], q.m[i] / swelldem::sphere_mass(1.0, q.r[i]),
                 q.x[i], q.y[i]);
  for (int k = 0; k < row; ++k)
    std::fprintf(f, "%zu 2 %.17g %.17g %.17g %.17g 0\n", q.size() + k + 1, d_row, rho_row, (k + 0.5) * d_row,
                 p.loaded.plate.y + r_row);
  std::fclose(f);
  std::printf("particles %zu plate_spheres %d dt %.9g k0 %.9g force %g width %.9g plate_y %.9g\n", q.size(), row,
              o.engine.dt(), s.k0, s.force, s.width, p.loaded.plate.y);
}
// The 3D cell of n grains at F = 0.5 N (the other keys the defaults).
Scene cell_scene(int n) {
  Scene s;
  s.dimension = 3;
  s.n_particles = n;
  s.force = 0.5;
  return s;
}

void lammps_data_3d(const std::string& file, int n, const std::string& packing_file, std::uint64_t seed) {
  Scene s = cell_scene(n);
  if (seed > 0) s.seed = seed;
  const Packing p = prepare(s);
  const Particles& q = p.loaded.particles;
  const Oedometer o = swelling_oedometer(p, s);
  const double c = 0.5 * s.width;  // swelldem's axis x = z = c, vertical y; LAMMPS's axis x = y = 0, vertical z
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + file);
  std::fprintf(f,
               "swelldem 3D cell, seed %llu: cylinder diameter %.17g axis x = y = 0 (z up), plate z %.17g "
               "mass %.17g force %g, k0 %.9g, dt %.9g (dem_bench lammps_data FILE 3)\n\n%zu atoms\n2 atom types\n\n",
               static_cast<unsigned long long>(s.seed), s.width, p.loaded.plate.y, p.loaded.plate.mass, s.force, s.k0,
               o.engine.dt(), q.size());
  std::fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n0 %.17g zlo zhi\n\nAtoms # sphere\n\n", -c, c, -c, c,
               3.0 * p.loaded.plate.y);
  for (std::size_t i = 0; i < q.size(); ++i)
    std::fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2 * q.r[i],
                 q.m[i] / swelldem::sphere_mass(1.0, q.r[i]), q.x[i] - c, q.z[i] - c, q.y[i]);
  std::fclose(f);
  if (!packing_file.empty()) {
    std::FILE* g = std::fopen(packing_file.c_str(), "w");
    if (!g) throw std::runtime_error("cannot write " + packing_file);
    const std::string text = packing_json(p);
    std::fwrite(text.data(), 1, text.size(), g);
    std::fclose(g);
  }
  std::printf("particles %zu dt %.9g k0 %.9g force %g diameter %.9g plate_y %.9g plate_mass %.9g schedule %ld\n",
              q.size(), o.engine.dt(), s.k0, s.force, s.width, p.loaded.plate.y, p.loaded.plate.mass, s.steps);
}

// `steps` rate-driver swelling steps of the packing with `threads`: CPU and wall seconds.
std::pair<double, double> swell_cell(const Packing& p, const Scene& s, long steps, int threads) {
  Oedometer o = swelling_oedometer(p, s);
  o.engine.set_threads(threads);
  const swelldem::GrowthLaw law(s.x_max, static_cast<double>(s.steps) / std::log(100.0));
  const double c0 = cpu_seconds(), w0 = wall_seconds();
  for (long k = 1; k <= steps; ++k) {
    o.engine.step();
    o.growth.apply(o.engine, law.x(static_cast<double>(k)));
    check_guards(o, k % 100 == 0);
  }
  return {cpu_seconds() - c0, wall_seconds() - w0};
}

void cell3d(long steps, const std::vector<int>& counts) {
  std::printf("3D cell (16 mm cylinder, F = 0.5 N): preparation, then %ld swelling steps (rate driver, 100000-step "
              "schedule)\n%7s %9s %9s %9s %9s %12s %9s %9s\n",
              steps, "n", "prep_cpu", "prep_wall", "h0_mm", "steps", "psteps/cpu", "ns/pstep", "2thr_x");
  for (int n : counts) {
    const Scene s = cell_scene(n);
    const double c0 = cpu_seconds(), w0 = wall_seconds();
    const Packing p = prepare(s);
    const double prep_cpu = cpu_seconds() - c0, prep_wall = wall_seconds() - w0;
    const auto [cpu1, wall1] = swell_cell(p, s, steps, 1);
    const auto [cpu2, wall2] = swell_cell(p, s, steps, 2);
    (void)cpu2;
    const double psteps = static_cast<double>(steps) * n;
    std::printf("%7d %9.1f %9.1f %9.3f %9ld %12.4g %9.1f %9.2f\n", n, prep_cpu, prep_wall, 1e3 * p.h0,
                p.deposition_steps + p.loading_steps, psteps / cpu1, 1e9 * cpu1 / psteps, wall1 / wall2);
  }
}

// The calling thread pinned to `core` (with core < 0: back to `all`, the cores it started with);
// false, and back to `all`, when the system refuses. Worker threads started later inherit the
// starting thread's mask.
bool pin_to(int core, const cpu_set_t& all) {
  cpu_set_t one;
  CPU_ZERO(&one);
  if (core >= 0) CPU_SET(core, &one);
  if (sched_setaffinity(0, sizeof(cpu_set_t), core < 0 ? &all : &one) == 0) return true;
  sched_setaffinity(0, sizeof(cpu_set_t), &all);
  return false;
}

// The median of v.
double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The geometric mean of ratios and its 95 % interval (Student t on the log ratios).
struct RatioSummary {
  double mean, lo, hi;
};
RatioSummary ratio_summary(const std::vector<double>& ratios) {
  const auto count = static_cast<double>(ratios.size());
  double mean = 0, var = 0;
  for (double r : ratios) mean += std::log(r) / count;
  if (ratios.size() < 2) return {std::exp(mean), std::exp(mean), std::exp(mean)};
  for (double r : ratios) var += (std::log(r) - mean) * (std::log(r) - mean) / (count - 1);
  const double half = swelldem::fit::student_t95(static_cast<int>(ratios.size()) - 1) * std::sqrt(var / count);
  return {std::exp(mean), std::exp(mean - half), std::exp(mean + half)};
}

// A stored packing, `reps` runs of `steps` rate-driver swelling steps on one thread, each from the
// loaded state: CPU us per grain-step of each run. With threads > 1 each repetition runs on one
// thread pinned to each of the first `threads` cores in turn, then on `threads` threads: the cores
// of a shared machine run at speeds that differ by up to 40 % for minutes, so the speed-up is
// given against the mean of the cores' one-thread times, and against the best the cores could do
// together, sharing the work in proportion to their speeds (1 / sum of 1 / t_c): the part of that
// ideal the threads reach does not depend on which core was slow. The summary: medians and the
// geometric means with their 95 % intervals over the repetitions.
void swell3d(const std::string& packing_file, long steps, int reps, int threads) {
  const Packing p = read_packing(packing_file);
  const Scene& s = p.scene;
  const double n = static_cast<double>(p.loaded.particles.size());
  {
    Oedometer o = swelling_oedometer(p, s);
    o.engine.step();
    std::printf("listed pairs per grain %.2f, touching pairs per grain %.2f, wall contacts per grain %.3f\n",
                static_cast<double>(o.engine.pair_count()) / n, static_cast<double>(o.engine.stats().pair_contacts) / n,
                static_cast<double>(o.engine.stats().wall_contacts) / n);
  }
  if (threads <= 1) {
    for (int rep = 1; rep <= reps; ++rep) {
      const auto [cpu, wall] = swell_cell(p, s, steps, 1);
      std::printf("swelldem %7zu %4d %12.1f %16.4f\n", p.loaded.particles.size(), rep, 1e6 * wall / steps,
                  1e6 * cpu / steps / n);
    }
    return;
  }
  cpu_set_t all;
  CPU_ZERO(&all);
  sched_getaffinity(0, sizeof(cpu_set_t), &all);
  std::printf("%4s  one thread, us/step on core 0 .. %d  %10s  %9s  %9s\n", "rep", threads - 1, "T us/step",
              "speed-up", "of ideal");
  std::vector<double> speedups, of_ideal;
  for (int rep = 1; rep <= reps; ++rep) {
    double sum_t = 0.0, sum_rate = 0.0;
    std::printf("%4d ", rep);
    for (int core = 0; core < threads; ++core) {
      const bool pinned = pin_to(core, all);
      const double t = swell_cell(p, s, steps, 1).second / static_cast<double>(steps);
      sum_t += t;
      sum_rate += 1.0 / t;
      std::printf(" %9.1f%s", 1e6 * t, pinned ? "" : " (not pinned)");
    }
    pin_to(-1, all);
    const double t_threads = swell_cell(p, s, steps, threads).second / static_cast<double>(steps);
    speedups.push_back(sum_t / threads / t_threads);
    of_ideal.push_back(1.0 / sum_rate / t_threads);
    std::printf("  %10.1f  %8.2fx  %8.1f%%\n", 1e6 * t_threads, speedups.back(), 100.0 * of_ideal.back());
  }
  const RatioSummary sp = ratio_summary(speedups), id = ratio_summary(of_ideal);
  std::printf("%d threads, %zu grains, %d repetitions: speed-up median %.2fx, geometric mean %.2fx (95%% CI %.2f-%.2f); "
              "of the cores' ideal: median %.1f%%, geometric mean %.1f%% (95%% CI %.1f-%.1f%%)\n",
              threads, p.loaded.particles.size(), reps, median_of(speedups), sp.mean, sp.lo, sp.hi,
              100.0 * median_of(of_ideal), 100.0 * id.mean, 100.0 * id.lo, 100.0 * id.hi);
}

// Interleaved repetitions of a general/specialised pair: rep k times the general variant, then the
// specialised one, so slow phases of a shared machine hit both alike. Prints the median time per
// step of each and the geometric mean of the per-repetition ratios with its 95 % confidence
// interval (Student t on the log ratios); "measurably faster" = the interval lies above 1.
template <class General, class Special>
void time_pair(const char* what, int reps, double per, General general, Special special) {
  std::vector<double> g, sp, ratios;
  for (int k = 0; k < reps; ++k) {
    g.push_back(general());
    sp.push_back(special());
    ratios.push_back(g.back() / sp.back());
  }
  const RatioSummary r = ratio_summary(ratios);
  std::printf("  %-44s %9.4f -> %9.4f us/step   speed-up %.3fx (95%% CI %.3f-%.3f, %d reps)%s\n", what,
              1e6 * median_of(g) / per, 1e6 * median_of(sp) / per, r.mean, r.lo, r.hi, reps,
              r.lo > 1.0 ? "  measurably faster" : "  NOT measurably faster");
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

// The same seeds prepared two ways, the default preparation (A) and one with `overrides` (B), each
// swelled with the ensemble's driver. A curve's neighbouring points are strongly correlated, so the
// two are compared on scalars of each packing (one value per seed, Welch's z of the difference of
// their means): h0 / d_mean (the loaded packing's height), the curve's mean over x, and its last
// point.
struct Prepared {
  double cpu = 0;
  long deposition_steps = 0, loading_steps = 0;
  std::vector<double> h0, curve_mean, final_value;
};
struct PackingScalars {
  double h0, curve_mean, final_value;
};
// One seed's packing prepared under `s` (its CPU time and steps added to `out`) and swelled: its
// scalars, or none when a guard stopped the swelling.
std::optional<PackingScalars> prepare_seed(Scene s, int seed, Prepared& out) {
  s.seed = static_cast<std::uint64_t>(seed);
  const double c0 = cpu_seconds();
  const Packing p = prepare(s);
  out.cpu += cpu_seconds() - c0;
  out.deposition_steps += p.deposition_steps;
  out.loading_steps += p.loading_steps;
  const RunResult r = swell(p, s, RunOptions{});
  if (!r.complete) {
    std::printf("  seed %d stopped: %s\n", seed, r.stop_message.c_str());
    return std::nullopt;
  }
  double sum = 0;
  for (std::size_t i = 1; i < r.curve.size(); ++i) sum += r.curve[i].dh_h0;
  return PackingScalars{p.h0 / (0.5 * (s.d_min + s.d_max)), sum / double(r.curve.size() - 1), r.curve.back().dh_h0};
}
void add(Prepared& P, const PackingScalars& v) {
  P.h0.push_back(v.h0);
  P.curve_mean.push_back(v.curve_mean);
  P.final_value.push_back(v.final_value);
}
void prepare_ab(int seeds, double force, const std::vector<std::string>& overrides) {
  Scene a = ensemble_driver(Scene{});
  a.force = force;
  Scene b = a;
  for (const auto& kv : overrides) set_override(b, kv);
  std::printf("default preparation (A) against (B):");
  for (const auto& kv : overrides) std::printf(" %s", kv.c_str());
  std::printf("; F = %g N, seeds 1-%d each, one thread, CPU time\n", force, seeds);
  Prepared A, B;
  for (int k = 1; k <= seeds; ++k) {  // interleaved: the machine's slow phases fall on both
    const auto va = prepare_seed(a, k, A), vb = prepare_seed(b, k, B);
    if (va && vb) {  // a seed a guard stopped in either is left out of both
      add(A, *va);
      add(B, *vb);
    }
  }
  const auto used = static_cast<double>(A.h0.size());
  std::printf("  %zu of %d seeds swelled to the end in both\n", A.h0.size(), seeds);
  for (const auto& [name, P] : {std::pair{"A", &A}, {"B", &B}})
    std::printf("  %s: %.3f s CPU per packing, %.0f deposition + %.0f loading steps\n", name, P->cpu / seeds,
                double(P->deposition_steps) / seeds, double(P->loading_steps) / seeds);
  std::printf("  %-26s %12s %12s %12s %10s %6s\n", "per packing", "A mean", "B mean", "B - A", "se", "z");
  for (const auto& [name, va, vb] : {std::tuple{"h0 / d_mean", &A.h0, &B.h0},
                                     {"dh/h0, mean over the curve", &A.curve_mean, &B.curve_mean},
                                     {"dh/h0 at the last point", &A.final_value, &B.final_value}}) {
    const auto sa = swelldem::fit::group_statistics(*va), sb = swelldem::fit::group_statistics(*vb);
    const double se = std::sqrt((sa.sd * sa.sd + sb.sd * sb.sd) / used);
    std::printf("  %-26s %12.6g %12.6g %+12.4g %10.3g %6.2f\n", name, sa.mean, sb.mean, sb.mean - sa.mean, se,
                (sb.mean - sa.mean) / se);
  }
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
  if (mode == "throughput")
    throughput(arg > 0 ? arg : 100000, argc > 3 ? std::atoi(argv[3]) : 1, argc > 4 ? std::atoi(argv[4]) : 1);
  else if (mode == "scaling") scaling(arg > 0 ? arg : 2000);
  else if (mode == "threads") threads_study(arg > 0 ? arg : 2000);
  else if (mode == "lammps_data" && argc > 3 && std::atoi(argv[3]) == 3)
    lammps_data_3d(argv[2], argc > 4 ? std::atoi(argv[4]) : 1000, argc > 5 ? argv[5] : "",
                   argc > 6 ? std::strtoull(argv[6], nullptr, 10) : 0);
  else if (mode == "lammps_data" && argc > 2) lammps_data(argv[2]);
  else if (mode == "cell3d") {
    std::vector<int> counts;
    for (int a = 3; a < argc; ++a) counts.push_back(std::atoi(argv[a]));
    cell3d(arg > 0 ? arg : 2000, counts.empty() ? std::vector<int>{1000, 4000, 16000} : counts);
  }
  else if (mode == "swell3d" && argc > 2)
    swell3d(argv[2], argc > 3 ? std::atol(argv[3]) : 20000, argc > 4 ? std::atoi(argv[4]) : 3,
            argc > 5 ? std::atoi(argv[5]) : 1);
  else if (mode == "kernels") kernels(arg > 0 ? arg : 20000);
  else if (mode == "prepare")
    prepare_study(arg > 0 ? static_cast<int>(arg) : 32, argc > 3 ? std::atof(argv[3]) : 0.5,
                  std::vector<std::string>(argv + std::min(argc, 4), argv + argc));
  else if (mode == "prepare_ab")
    prepare_ab(arg > 0 ? static_cast<int>(arg) : 32, argc > 3 ? std::atof(argv[3]) : 0.5,
               std::vector<std::string>(argv + std::min(argc, 4), argv + argc));
  else if (mode == "reload")
    reload_study(arg > 0 ? static_cast<int>(arg) : 32, argc > 3 ? std::atof(argv[3]) : 0.909,
                 argc > 4 ? std::atof(argv[4]) : 0.5);
  else {
    std::printf("usage: dem_bench throughput|scaling|threads|lammps_data|cell3d|swell3d|kernels|prepare|prepare_ab|reload [N] ...\n"
                "  dem_bench lammps_data FILE 3 [n]: the 3D cell as a LAMMPS data file (atom_style sphere: id type "
                "diameter density x y z, type 1 grains, SI; cylinder, plate and dt in the title line)\n");
    return 1;
  }
  return 0;
} catch (const GuardStop& stop) {
  std::printf("run stopped: %s\n", stop.what());
  return 1;
}
