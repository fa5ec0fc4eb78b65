// The DEM engine: force loop (contact laws, friction, damping), velocity-Verlet
// integrator, Verlet neighbour list. See include/swelldem/dem/engine.hpp.
#include "swelldem/dem/engine.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/material.hpp"
#include "swelldem/distribute/parallel.hpp"

namespace swelldem::dem {

void Particles::add(double x_, double y_, double r_, double rho, double k_) {
  const double mass = sphere_mass(rho, r_);
  x.push_back(x_);
  y.push_back(y_);
  vx.push_back(0.0);
  vy.push_back(0.0);
  omega.push_back(0.0);
  fx.push_back(0.0);
  fy.push_back(0.0);
  torque.push_back(0.0);
  r.push_back(r_);
  m.push_back(mass);
  inv_m.push_back(1.0 / mass);
  inv_I.push_back(1.0 / sphere_inertia(mass, r_));
  k.push_back(k_);
}

namespace {
inline double harmonic(double a, double b) { return 2.0 * a * b / (a + b); }  // k_c = 2 k_i k_j / (k_i + k_j)
inline double sgn(double v) { return (v > 0.0 ? 1.0 : 0.0) - (v < 0.0 ? 1.0 : 0.0); }  // branch-free
// Part t of T of [0, n): contiguous, in order, sizes differing by at most one.
inline std::pair<std::size_t, std::size_t> part(std::size_t n, int t, int T) {
  return {n * static_cast<std::size_t>(t) / static_cast<std::size_t>(T),
          n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(T)};
}
// Blocks of the contact statistics: pairs and particles are summed per fixed block, the blocks in
// order, so no sum depends on how the blocks are shared out among threads.
constexpr std::size_t kPairBlock = 512, kParticleBlock = 512;
// The force loop's chunks of particles: pass 1 on a chunk's pairs (i, j), then pass 2 on its
// particles, while pass 1's results are still in cache (a multiple of kParticleBlock).
constexpr std::size_t kChunk = 4 * kParticleBlock;
inline std::size_t blocks_of(std::size_t n, std::size_t block) { return (n + block - 1) / block; }

// The hot loops are compiled three times, for AVX-512, AVX2 and baseline x86-64, and run with the
// widest the CPU has: a contact's cost is mostly square roots and divisions, and the divider takes
// 8, 4 or 2 of them at once. Every clone does the same IEEE operations in the same order (no
// contraction into FMA: -ffp-contract=off), so every clone gives the same bits. `loop` is a lambda
// marked SWELLDEM_INLINE, inlined into (and so compiled for) each clone.
#define SWELLDEM_INLINE __attribute__((always_inline))
#if defined(__x86_64__)
template <class F>
__attribute__((target("avx512f"))) void on_avx512(const F& loop) { loop(); }
template <class F>
__attribute__((target("avx2"))) void on_avx2(const F& loop) { loop(); }
enum class Simd { baseline, avx2, avx512 };
inline Simd widest_simd() {
  static const Simd level = __builtin_cpu_supports("avx512f") ? Simd::avx512
                            : __builtin_cpu_supports("avx2")  ? Simd::avx2
                                                              : Simd::baseline;
  return level;
}
template <class F>
void with_widest_simd(const F& loop) {
  switch (widest_simd()) {
    case Simd::avx512: on_avx512(loop); break;
    case Simd::avx2: on_avx2(loop); break;
    case Simd::baseline: loop(); break;
  }
}
#else
template <class F>
void with_widest_simd(const F& loop) { loop(); }
#endif
}  // namespace

// Thread t of T: its chunks [k0, k1), the same in the force loop and in every particle-wise loop.
std::pair<std::size_t, std::size_t> Engine::thread_chunks(int t, int T) const {
  return part(blocks_of(p_.size(), kChunk), t, T);
}

std::pair<std::size_t, std::size_t> Engine::particle_range(int t, int T) const {
  const std::size_t n = p_.size();
  const auto [k0, k1] = thread_chunks(t, T);
  return {std::min(n, k0 * kChunk), std::min(n, k1 * kChunk)};
}

int engine_threads(int requested, std::size_t n) {
  if (requested < 0) throw InputError("invalid DEM parameters: threads must be >= 0 (0 = automatic)");
  if (requested > 0) return requested;
  return n >= kAutoThreadsMinParticles && !in_parallel_runs() ? default_threads() : 1;
}

Engine::Engine(const EngineParams& params, Particles particles) : params_(params), p_(std::move(particles)) {
  check_particles();
  eta_ = damping_for_restitution(params_.law, params_.restitution);
  kappa_ = kappa(params_.nu);
  const double d_max = 2.0 * *std::max_element(p_.r.begin(), p_.r.end());
  skin_ = params_.skin > 0 ? params_.skin : 0.15 * d_max;
  for (auto& h : ftw_) h.assign(p_.size(), 0.0);
  team_ = WorkerTeam(engine_threads(params_.threads, p_.size()));
  select_force_loop();
  dvx_.assign(p_.size(), 0.0);
  dvy_.assign(p_.size(), 0.0);
  materials_changed();
}

Engine::Engine(const EngineParams& params, EngineState st) : Engine(params, std::move(st.particles)) {
  const std::size_t n = p_.size();
  auto need = [](bool ok, const std::string& why) {
    if (!ok) throw InputError("invalid engine state: " + why);
  };
  need(st.pair_i.size() == st.pair_j.size() && st.pair_i.size() == st.pair_ft.size(),
       "the pair history arrays differ in length");
  for (std::size_t c = 0; c < st.pair_i.size(); ++c) {
    const auto i = st.pair_i[c], j = st.pair_j[c];
    need(i >= 0 && i < j && static_cast<std::size_t>(j) < n, fmt::format("pair {} ({}, {}) is not i < j < {}", c, i, j, n));
    need(c == 0 || st.pair_i[c - 1] < i || (st.pair_i[c - 1] == i && st.pair_j[c - 1] < j),
         fmt::format("pair {} ({}, {}) is out of order", c, i, j));
    need(std::isfinite(st.pair_ft[c]), fmt::format("pair {} has a non-finite history", c));
  }
  for (auto& h : st.wall_ft) {
    need(h.size() == n, "a wall history does not have one value per particle");
    for (double f : h) need(std::isfinite(f), "a wall history value is not finite");
  }
  need(std::isfinite(st.time) && st.time >= 0 && st.steps >= 0, "time and step count must be finite and >= 0");
  plate_ = st.plate;
  time_ = st.time;
  steps_ = st.steps;
  pi_ = std::move(st.pair_i);
  pj_ = std::move(st.pair_j);
  ft_ = std::move(st.pair_ft);
  for (std::size_t w = 0; w < ftw_.size(); ++w) ftw_[w] = std::move(st.wall_ft[w]);
}

void Engine::check_particles() const {
  const auto& q = params_;
  auto need = [](bool ok, const std::string& why) {
    if (!ok) throw InputError("invalid DEM parameters: " + why);
  };
  need(q.mu >= 0 && q.mu_wall >= 0, "friction must be >= 0");
  need(q.local_damping >= 0 && q.local_damping < 1, "local_damping must be in [0, 1)");
  need(q.dt_safety > 0 && q.dt_fixed >= 0, "dt_safety must be > 0 and dt >= 0");
  need(q.threads >= 0, "threads must be >= 0 (0 = automatic)");
  need(std::isfinite(q.gx) && std::isfinite(q.gy), "gravity must be finite");
  const std::size_t n = p_.size();
  need(n >= 1, "at least one particle");
  for (const auto* v : {&p_.y, &p_.vx, &p_.vy, &p_.omega, &p_.fx, &p_.fy, &p_.torque, &p_.r, &p_.m, &p_.inv_m,
                        &p_.inv_I, &p_.k})
    need(v->size() == n, "the particle arrays differ in length");
  for (std::size_t i = 0; i < n; ++i)
    need(p_.r[i] > 0 && p_.m[i] > 0 && p_.k[i] > 0, fmt::format("particle {} needs r, m, k > 0", i));
  if (q.walls.left || q.walls.right || q.walls.bottom) need(q.walls.k > 0, "wall stiffness must be > 0");
}

EngineState Engine::state() const {
  EngineState s;
  s.particles = p_;
  for (auto* v : {&s.particles.fx, &s.particles.fy, &s.particles.torque}) std::fill(v->begin(), v->end(), 0.0);
  s.plate = plate_;
  s.time = time_;
  s.steps = steps_;
  for (std::size_t c = 0; c < ft_.size(); ++c)
    if (ft_[c] != 0.0) {
      s.pair_i.push_back(pi_[c]);
      s.pair_j.push_back(pj_[c]);
      s.pair_ft.push_back(ft_[c]);
    }
  for (std::size_t w = 0; w < ftw_.size(); ++w) s.wall_ft[w] = ftw_[w];
  return s;
}

void Engine::set_friction(double mu, double mu_wall) {
  if (!(mu >= 0 && mu_wall >= 0)) throw InputError("invalid DEM parameters: friction must be >= 0");
  params_.mu = mu;
  params_.mu_wall = mu_wall;
  select_force_loop();
}

void Engine::set_local_damping(double alpha) {
  if (!(alpha >= 0 && alpha < 1)) throw InputError("invalid DEM parameters: local_damping must be in [0, 1)");
  params_.local_damping = alpha;
  select_force_loop();
}

void Engine::materials_changed() {
  const std::size_t n = p_.size();
  struct Extremes {
    double m_min = std::numeric_limits<double>::infinity(), k_max = 0, r_min = m_min, r_max = 0, growth = 0;
  };
  const bool have_build = rb_.size() == n;
  std::vector<Extremes> parts(static_cast<std::size_t>(team_.size()));
  auto scan = [&](int t, int T) {  // minima and maxima: the same whatever the parts
    const auto [i0, i1] = particle_range(t, T);
    Extremes e;
    for (std::size_t i = i0; i < i1; ++i) {
      e.m_min = std::min(e.m_min, p_.m[i]);
      e.k_max = std::max(e.k_max, p_.k[i]);
      e.r_min = std::min(e.r_min, p_.r[i]);
      e.r_max = std::max(e.r_max, p_.r[i]);
    }
    if (have_build)
      for (std::size_t i = i0; i < i1; ++i) e.growth = std::max(e.growth, p_.r[i] - rb_[i]);
    parts[static_cast<std::size_t>(t)] = e;
  };
  team_.run(scan);
  double m_min = parts[0].m_min, k_max = parts[0].k_max, r_min = parts[0].r_min, r_max = parts[0].r_max,
         growth = parts[0].growth;
  for (const Extremes& e : parts) {
    m_min = std::min(m_min, e.m_min);
    k_max = std::max(k_max, e.k_max);
    r_min = std::min(r_min, e.r_min);
    r_max = std::max(r_max, e.r_max);
    growth = std::max(growth, e.growth);
  }
  m_min_ = m_min;
  max_growth_ = growth;
  // Floor of k_n,max: the stiffest possible wall contact (largest radius, stiffest particle, wall) at a small overlap.
  const double kc = harmonic(k_max, std::max(k_max, params_.walls.k));
  const double delta = params_.dt_floor_overlap * r_min;
  kn_floor_ = with_contact_law(params_.law, [&](auto law) { return law.normal(kc, r_max, delta).stiffness; });
}

void Engine::set_gravity(double gx, double gy) {
  if (!(std::isfinite(gx) && std::isfinite(gy))) throw InputError("invalid DEM parameters: gravity must be finite");
  params_.gx = gx;
  params_.gy = gy;
  select_force_loop();
}

void Engine::set_wall_stiffness(double k) {
  if (!(k > 0 && std::isfinite(k))) throw InputError("invalid DEM parameters: wall stiffness must be > 0");
  params_.walls.k = k;
  materials_changed();
}

void Engine::set_dt_fixed(double dt) {
  if (!(dt >= 0 && std::isfinite(dt))) throw InputError("invalid DEM parameters: dt must be >= 0");
  params_.dt_fixed = dt;
  estimate_dt();
}

void Engine::set_threads(int threads) {
  const int t = engine_threads(threads, p_.size());
  params_.threads = threads;
  if (t != team_.size()) team_ = WorkerTeam(t);
}

void Engine::estimate_dt() {
  if (params_.dt_fixed > 0) {
    dt_ = params_.dt_fixed;
    return;
  }
  // dt = dt_safety sqrt(m_min / k_n,max): k_n,max the stiffest contact of the last force evaluation.
  dt_ = params_.dt_safety * std::sqrt(m_min_ / std::max(stats_.kn_max, kn_floor_));
}

// ---------------------------------------------------------------------------------------------
// Integrator: velocity Verlet. x and v are synchronised at the end of every step.
//   v += a(t) dt/2;  x += v dt;  a(t+dt) = F(x(t+dt), v(t+dt/2)) / m;  v += a(t+dt) dt/2
// The tangential spring is incremented with the half-step velocity, which is exactly the
// displacement rate of the drift just done. The viscous damping uses the predicted end-of-step
// velocity v(t+dt/2) + a(t) dt/2 (= v(t) + a(t) dt): with the half-step velocity alone it would be
// evaluated dt/2 late, a first-order error (the restitution would drift with dt); with the
// predictor the scheme stays second order.
void Engine::evaluate_forces() {
  if (forces_valid_) return;
  if (need_build_) build_neighbours();
  dt_ = 0.0;  // first evaluation: no tangential increment
  (this->*forces_)();
  estimate_dt();
  forces_valid_ = true;
}

void Engine::step() {
  evaluate_forces();
  const double h = dt_;
  (this->*kick_first_)(0.5 * h);
  drift(h);
  if (need_build_) build_neighbours();
  (this->*forces_)();
  (this->*kick_second_)(0.5 * h);
  time_ += h;
  ++steps_;
  estimate_dt();
}

namespace {
// The particle half of a kick, a free function on restrict pointers so that it vectorises.
template <bool Gravity, bool LocalDamping, bool Rotation, bool First>
SWELLDEM_INLINE inline void kick_particles(std::size_t n, double* __restrict vx, double* __restrict vy,
                                           double* __restrict w, const double* __restrict fx,
                                           const double* __restrict fy, const double* __restrict tq,
                                           const double* __restrict m, const double* __restrict im,
                                           const double* __restrict iI, double* __restrict dvx,
                                           double* __restrict dvy, double gx, double gy, double alpha, double h) {
  for (std::size_t i = 0; i < n; ++i) {
    double Fx = fx[i], Fy = fy[i];
    if constexpr (Gravity) {
      Fx += m[i] * gx;
      Fy += m[i] * gy;
    }
    if constexpr (LocalDamping) {  // Cundall: F - alpha |F| sign(v), per degree of freedom
      Fx -= alpha * std::abs(Fx) * sgn(vx[i]);
      Fy -= alpha * std::abs(Fy) * sgn(vy[i]);
    }
    const double ax = Fx * im[i] * h, ay = Fy * im[i] * h;
    vx[i] += ax;
    vy[i] += ay;
    if constexpr (Rotation) {
      double T = tq[i];
      if constexpr (LocalDamping) T -= alpha * std::abs(T) * sgn(w[i]);
      w[i] += T * iI[i] * h;
    }
    if constexpr (First) {  // a(t) dt/2, for the damping's velocity predictor
      dvx[i] = ax;
      dvy[i] = ay;
    }
  }
  if constexpr (!Gravity) (void)m, (void)gx, (void)gy;
  if constexpr (!Rotation) (void)w, (void)tq, (void)iI;
  if constexpr (!LocalDamping) (void)alpha;
  if constexpr (!First) (void)dvx, (void)dvy;
}
}  // namespace

template <bool Gravity, bool LocalDamping, bool Rotation, bool First>
void Engine::kick(double h) {
  const double alpha = params_.local_damping;
  auto particles = [&](int t, int T) {
    const auto range = particle_range(t, T);  // not a structured binding: clang 14 cannot capture one
    const std::size_t i0 = range.first, i1 = range.second;
    with_widest_simd([&]() SWELLDEM_INLINE {
      kick_particles<Gravity, LocalDamping, Rotation, First>(
          i1 - i0, p_.vx.data() + i0, p_.vy.data() + i0, p_.omega.data() + i0, p_.fx.data() + i0,
          p_.fy.data() + i0, p_.torque.data() + i0, p_.m.data() + i0, p_.inv_m.data() + i0, p_.inv_I.data() + i0,
          dvx_.data() + i0, dvy_.data() + i0, params_.gx, params_.gy, alpha, h);
    });
  };
  team_.run(particles);
  if (plate_.active) {  // the plate is weightless: only the load and the particles act on it
    double F = plate_.contact_force - plate_.load;
    if constexpr (LocalDamping) F -= alpha * std::abs(F) * sgn(plate_.v);
    const double a = F / plate_.mass * h;
    plate_.v += a;
    if constexpr (First) plate_dv_ = a;
  }
}

namespace {
// The particle half of a drift; returns true when a particle moved `reach` or more from where the
// Verlet list was built (or is not finite).
SWELLDEM_INLINE inline bool drift_particles(std::size_t n, double* __restrict x, double* __restrict y,
                                            const double* __restrict vx, const double* __restrict vy,
                                            const double* __restrict xb, const double* __restrict yb, double reach,
                                            double h) {
  const double reach2 = reach * reach;
  bool far = false;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += vx[i] * h;
    y[i] += vy[i] * h;
    const double dx = x[i] - xb[i], dy = y[i] - yb[i];
    far |= !(dx * dx + dy * dy < reach2);
  }
  return far;
}
}  // namespace

void Engine::drift(double h) {
  if (plate_.active) plate_.y += plate_.v * h;
  if (all_pairs_) {  // a few particles: every pair is in the list, no displacement tracking, no search ever
    for (std::size_t i = 0; i < p_.size(); ++i) {
      p_.x[i] += p_.vx[i] * h;
      p_.y[i] += p_.vy[i] * h;
    }
    return;
  }
  // Verlet list valid while every particle moved + grew less than skin/2 since the build.
  const double reach = 0.5 * skin_ - max_growth_;
  std::atomic<bool> far{!(reach > 0.0)};
  auto particles = [&](int t, int T) {
    const auto [i0, i1] = particle_range(t, T);
    if (drift_particles(i1 - i0, p_.x.data() + i0, p_.y.data() + i0, p_.vx.data() + i0, p_.vy.data() + i0,
                        xb_.data() + i0, yb_.data() + i0, reach, h))
      far.store(true, std::memory_order_relaxed);
  };
  team_.run(particles);
  if (far.load(std::memory_order_relaxed)) need_build_ = true;
}

// ---------------------------------------------------------------------------------------------
// Force loop. For every pair of the Verlet list and every wall: overlap, normal law, damping,
// tangential spring with Coulomb cap. Forces on i from j: -F_n n + F_t t, n from i to j,
// t = (-n_y, n_x). Tangential history ft = force along t, incremented by k_t v_t dt.
//   pass 1, per block of pairs: pair_forces, each pair on its own and branch-free (a pair not
//     touching computes and discards), writing only its own results; then pair_statistics,
//     the block's sums in 8 fixed lanes. Both vectorise; blocks go to threads at will.
//   pass 2, per block of particles: particle_forces, each particle sums the forces its pairs
//     exert on it in pair order (the order a scatter in pair order would add them), then its walls.
// Both passes go chunk by chunk of kChunk particles: pass 1 on the chunk's pairs (i, j), then
// pass 2 on its particles (their pairs (h, i) have h < i: this chunk or an earlier one).
namespace {

// The arrays pass 1 reads and writes (an Engine's; results: one value per pair).
struct PairArrays {
  const std::int32_t *pi, *pj;
  const double *x, *y, *vx, *vy, *w, *r, *k, *im;
  const double *dvx, *dvy;  // v(t+dt) - v(t+dt/2), predicted
  double* ft;               // tangential history, updated
  // Per pair c: the force on pi (on pj: minus it), and the torques on pi and pj at t[2c], t[2c + 1].
  double *fx, *fy, *t;
  // Per pair of the block [c0, c1) at c - c0, for the statistics (0 when not touching).
  double *fn, *delta, *kn, *half_rs, *ratio;
};
constexpr std::size_t kPairOutputs = 4;  // doubles per pair in pair_out_: fx, fy and two torques
constexpr std::size_t kBlockOutputs = 5;  // doubles per pair of a block for its statistics
struct PairCoefficients {
  double eta, kappa, mu, dt;
};

template <class Law, bool Friction>
SWELLDEM_INLINE inline void pair_forces(std::size_t c0, std::size_t c1, const PairArrays a, const PairCoefficients q) {
#if defined(__clang__)  // the same promise in each compiler's words: no pair writes what another reads
#pragma clang loop vectorize(assume_safety)
#else
#pragma GCC ivdep
#endif
  for (std::size_t c = c0; c < c1; ++c) {
    const std::int32_t i = a.pi[c], j = a.pj[c];
    const double dx = a.x[j] - a.x[i], dy = a.y[j] - a.y[i];
    const double d2 = dx * dx + dy * dy, rs = a.r[i] + a.r[j];
    const bool touch = d2 < rs * rs;
    // One division for k_c = 2 k_i k_j / (k_i + k_j), R* = r_i r_j / (r_i + r_j) and
    // m* = m_i m_j / (m_i + m_j) = 1 / (1/m_i + 1/m_j).
    const double sk = a.k[i] + a.k[j], sim = a.im[i] + a.im[j];
    const double s = 1.0 / (sk * rs * sim);
    const double kc = 2.0 * a.k[i] * a.k[j] * (rs * sim) * s;
    const double rstar = a.r[i] * a.r[j] * (sk * sim) * s;
    const double mstar = sk * rs * s;
    const double d = std::sqrt(d2), inv_d = 1.0 / d;
    const double nx = dx * inv_d, ny = dy * inv_d, delta = touch ? rs - d : 0.0;
    const NormalResponse e = Law::normal(kc, rstar, delta);
    // -d(delta)/dt at the end of the step (predicted), for the damping
    const double vn = (a.vx[j] - a.vx[i] + a.dvx[j] - a.dvx[i]) * nx + (a.vy[j] - a.vy[i] + a.dvy[j] - a.dvy[i]) * ny;
    double fn = e.force - q.eta * std::sqrt(mstar * e.stiffness) * vn;
    fn = touch && fn > 0.0 ? fn : 0.0;  // no attraction
    double fxi = -fn * nx, fyi = -fn * ny;
    if constexpr (Friction) {
      const double ai = a.r[i] - 0.5 * delta, aj = a.r[j] - 0.5 * delta;  // lever arms to the contact plane
      const double tx = -ny, ty = nx;
      const double vt = (a.vx[j] - a.vx[i]) * tx + (a.vy[j] - a.vy[i]) * ty - (a.w[i] * ai + a.w[j] * aj);
      double f = a.ft[c] + q.kappa * e.stiffness * vt * q.dt;  // incremental spring, k_t = kappa k_n
      const double cap = q.mu * fn;                             // Coulomb
      f = f > cap ? cap : (f < -cap ? -cap : f);
      fxi += f * tx;
      fyi += f * ty;
      a.ft[c] = touch ? f : 0.0;
      a.t[2 * c] = touch ? ai * f : 0.0;
      a.t[2 * c + 1] = touch ? aj * f : 0.0;
    }
    a.fx[c] = touch ? fxi : 0.0;
    a.fy[c] = touch ? fyi : 0.0;
    const std::size_t b = c - c0;
    a.fn[b] = fn;
    a.delta[b] = delta;
    a.kn[b] = touch ? e.stiffness : 0.0;
    a.half_rs[b] = touch ? 0.5 * rs : 0.0;
    a.ratio[b] = delta / std::min(a.r[i], a.r[j]);  // overlap / smaller radius
  }
}

// A block's statistics summed in 8 lanes (lane l takes pairs c0 + l, c0 + l + 8, ...), the lanes
// then added in order: a fixed order whatever the vector width. `first` of the largest ratio: the
// first pair in pair order that has it.
struct Lanes {
  double fn[8] = {}, delta[8] = {}, half_rs[8] = {}, kn[8] = {}, ratio[8] = {};
  std::int64_t count[8] = {}, first[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
};
SWELLDEM_INLINE inline void add_lanes(Lanes& L, std::size_t c, std::size_t lanes, const PairArrays& a) {
  for (std::size_t l = 0; l < lanes; ++l) {
    const std::size_t e = c + l;  // in the block's scratch
    L.fn[l] += a.fn[e];
    L.delta[l] += a.delta[e];
    L.half_rs[l] += a.half_rs[e];
    L.count[l] += a.half_rs[e] > 0.0;
    L.kn[l] = a.kn[e] > L.kn[l] ? a.kn[e] : L.kn[l];
    const bool larger = a.ratio[e] > L.ratio[l];
    L.ratio[l] = larger ? a.ratio[e] : L.ratio[l];
    L.first[l] = larger ? static_cast<std::int64_t>(e) : L.first[l];
  }
}
SWELLDEM_INLINE inline ContactStats pair_statistics(std::size_t c0, std::size_t c1, const PairArrays a) {
  Lanes L;
  std::size_t c = 0;  // the block's pairs, from its scratch
  for (; c + 8 <= c1 - c0; c += 8) add_lanes(L, c, 8, a);
  add_lanes(L, c, c1 - c0 - c, a);
  ContactStats s;
  long first = -1;
  for (std::size_t l = 0; l < 8; ++l) {
    s.sum_normal_force += L.fn[l];
    s.sum_overlap += L.delta[l];
    s.sum_radius += L.half_rs[l];
    s.pair_contacts += L.count[l];
    s.kn_max = std::max(s.kn_max, L.kn[l]);
    if (L.ratio[l] > s.max_overlap_ratio || (L.ratio[l] == s.max_overlap_ratio && L.first[l] >= 0 && L.first[l] < first)) {
      s.max_overlap_ratio = L.ratio[l];
      first = static_cast<long>(L.first[l]);
    }
  }
  if (first >= 0) {
    const std::size_t f = c0 + static_cast<std::size_t>(first);
    s.max_overlap_particle = a.r[a.pi[f]] <= a.r[a.pj[f]] ? a.pi[f] : a.pj[f];
  }
  return s;
}

// Adds block b's statistics to the total of the blocks before it.
void add_block(ContactStats& total, const ContactStats& b) {
  if (b.max_overlap_ratio > total.max_overlap_ratio) {
    total.max_overlap_ratio = b.max_overlap_ratio;
    total.max_overlap_particle = b.max_overlap_particle;
  }
  total.kn_max = std::max(total.kn_max, b.kn_max);
  total.sum_normal_force += b.sum_normal_force;
  total.sum_overlap += b.sum_overlap;
  total.sum_radius += b.sum_radius;
  total.pair_contacts += b.pair_contacts;
  total.wall_contacts += b.wall_contacts;
}

}  // namespace

template <class Law, bool Friction>
void Engine::forces() {
  const std::size_t n = p_.size(), np = pi_.size();
  if (pair_out_.size() != kPairOutputs * np) pair_out_.resize(kPairOutputs * np);
  double* out = pair_out_.data();
  const PairArrays arrays{pi_.data(), pj_.data(), p_.x.data(), p_.y.data(), p_.vx.data(), p_.vy.data(),
                          p_.omega.data(), p_.r.data(), p_.k.data(), p_.inv_m.data(), dvx_.data(), dvy_.data(),
                          ft_.data(), out, out + np, out + 2 * np, nullptr, nullptr, nullptr, nullptr, nullptr};
  const std::size_t scratch = kBlockOutputs * kPairBlock;  // each thread's block statistics scratch
  if (block_scratch_.size() != scratch * static_cast<std::size_t>(team_.size()))
    block_scratch_.assign(scratch * static_cast<std::size_t>(team_.size()), 0.0);
  const PairCoefficients coefficients{eta_, kappa_, params_.mu, dt_};
  // Chunk k holds particles [k kChunk, (k+1) kChunk) and their pairs (i, j): pairs
  // [chunk_pairs_[k], chunk_pairs_[k+1]), in blocks of kPairBlock from the chunk's first pair.
  const std::size_t particle_blocks = blocks_of(n, kParticleBlock);
  pair_stats_.assign(chunk_blocks_.back(), ContactStats{});
  wall_stats_.assign(particle_blocks, ContactStats{});
  block_plate_.assign(particle_blocks, 0.0);
  // Thread t takes the chunks [K t/T, K (t+1)/T) (its particles, the ones its kicks and drift
  // move): pass 1 and pass 2 chunk by chunk. A particle block with a pair in an earlier thread's
  // chunk (block_low_chunk_) waits for the second round, after every thread's pass 1. Two hand-overs
  // per evaluation, and each particle's data stays on one core.
  auto pair_block = [&](PairArrays& a, std::size_t k, std::size_t b) {
    const std::size_t from = chunk_pairs_[k] + b * kPairBlock, to = std::min(chunk_pairs_[k + 1], from + kPairBlock);
    with_widest_simd([&]() SWELLDEM_INLINE {
      pair_forces<Law, Friction>(from, to, a, coefficients);
      pair_stats_[chunk_blocks_[k] + b] = pair_statistics(from, to, a);
    });
  };
  auto particle_block = [&](std::size_t b) {
    particle_forces<Law, Friction>(b * kParticleBlock, std::min(n, (b + 1) * kParticleBlock), wall_stats_[b],
                                   block_plate_[b]);
  };
  // The particle blocks of chunks [k0, k1).
  auto blocks_of_chunks = [&](std::size_t k0, std::size_t k1) {
    return std::pair{k0 * kChunk / kParticleBlock, std::min(particle_blocks, k1 * kChunk / kParticleBlock)};
  };
  auto own_chunks = [&](int t, int T) {
    const auto [k0, k1] = thread_chunks(t, T);
    PairArrays a = arrays;
    double* mine = block_scratch_.data() + static_cast<std::size_t>(t) * scratch;
    a.fn = mine;
    a.delta = mine + kPairBlock;
    a.kn = mine + 2 * kPairBlock;
    a.half_rs = mine + 3 * kPairBlock;
    a.ratio = mine + 4 * kPairBlock;
    for (std::size_t k = k0; k < k1; ++k) {
      for (std::size_t b = 0; b < chunk_blocks_[k + 1] - chunk_blocks_[k]; ++b) pair_block(a, k, b);
      const auto [b0, b1] = blocks_of_chunks(k, k + 1);
      for (std::size_t b = b0; b < b1; ++b)
        if (block_low_chunk_[b] >= k0) particle_block(b);
    }
  };
  team_.run(own_chunks);
  if (team_.size() > 1) {
    auto waiting_blocks = [&](int t, int T) {
      const auto [k0, k1] = thread_chunks(t, T);
      const auto [b0, b1] = blocks_of_chunks(k0, k1);
      for (std::size_t b = b0; b < b1; ++b)
        if (block_low_chunk_[b] < k0) particle_block(b);
    };
    team_.run(waiting_blocks);
  }
  // Pairs' blocks in order, then the walls' blocks in order.
  ContactStats s;
  for (const ContactStats& b : pair_stats_) add_block(s, b);
  double plate_force = 0.0;
  for (std::size_t b = 0; b < particle_blocks; ++b) {
    add_block(s, wall_stats_[b]);
    plate_force += block_plate_[b];
  }
  stats_ = s;
  plate_.contact_force = plate_force;
}

// Pass 2 for particles [i0, i1): the sums of their pairs' forces and torques, then their walls,
// with the walls' statistics and the plate's force.
template <class Law, bool Friction>
void Engine::particle_forces(std::size_t i0, std::size_t i1, ContactStats& s, double& plate_force) {
  const std::size_t np = pi_.size();
  const double* __restrict on_x = pair_out_.data();  // pass 1's force on pi of each pair
  const double* __restrict on_y = on_x + np;
  const double* __restrict on_t = on_y + np;  // the torques on pi and pj of each pair
  const std::int32_t* __restrict incidence = incidence_.data();
  const std::int32_t* __restrict start = incidence_start_.data();
  static constexpr double kSide[2] = {1.0, -1.0};  // a load, not a branch on the side
  const double* __restrict x = p_.x.data();
  const double* __restrict y = p_.y.data();
  const double* __restrict vx = p_.vx.data();
  const double* __restrict vy = p_.vy.data();
  const double* __restrict w = p_.omega.data();
  const double* __restrict r = p_.r.data();
  const double* __restrict m = p_.m.data();
  const double* __restrict k = p_.k.data();
  const double* __restrict dvx_p = dvx_.data();
  const double* __restrict dvy_p = dvy_.data();
  double* __restrict fx = p_.fx.data();
  double* __restrict fy = p_.fy.data();
  double* __restrict tq = p_.torque.data();
  for (std::size_t i = i0; i < i1; ++i) {
    double sx = 0.0, sy = 0.0, st = 0.0;
    for (std::int32_t q = start[i]; q < start[i + 1]; ++q) {  // i's side of its pairs, in pair order
      const auto h = static_cast<std::size_t>(incidence[q]);  // 2 c on pi, 2 c + 1 on pj
      const double side = kSide[h & 1];                        // Newton's third law: x + (-f) is x - f
      sx += side * on_x[h >> 1];
      sy += side * on_y[h >> 1];
      if constexpr (Friction) st += on_t[h];
    }
    fx[i] = sx;
    fy[i] = sy;
    if constexpr (Friction) tq[i] = st;
  }

  // Walls: n from the particle to the wall, the wall as body j (rigid, not rotating, R* = r_i, m* = m_i).
  const Walls& W = params_.walls;
  const double eta = eta_, kappa = kappa_, dt = dt_, kw = W.k, mu_w = params_.mu_wall, pdv = plate_dv_;
  auto wall = [&](std::size_t i, double delta, double nx, double ny, double wvy, double wdvy, double& hist) {
    const double kc = W.k > 0 ? harmonic(k[i], kw) : k[i];
    const NormalResponse e = Law::normal(kc, r[i], delta);
    const double dvx = -vx[i], dvy = wvy - vy[i];
    const double vn = (dvx - dvx_p[i]) * nx + (dvy + wdvy - dvy_p[i]) * ny;  // predicted, as for pairs
    double fn = e.force - eta * std::sqrt(m[i] * e.stiffness) * vn;
    fn = fn > 0.0 ? fn : 0.0;
    double fxi = -fn * nx, fyi = -fn * ny;
    if constexpr (Friction) {
      const double a = r[i] - delta;  // lever arm to the wall plane
      const double tx = -ny, ty = nx;
      const double vt = dvx * tx + dvy * ty - w[i] * a;
      double f = hist + kappa * e.stiffness * vt * dt;
      const double cap = mu_w * fn;
      f = f > cap ? cap : (f < -cap ? -cap : f);
      hist = f;
      fxi += f * tx;
      fyi += f * ty;
      tq[i] += a * f;
    } else {
      (void)hist, (void)kappa, (void)dt, (void)mu_w, (void)w;
    }
    fx[i] += fxi;
    fy[i] += fyi;
    s.kn_max = std::max(s.kn_max, e.stiffness);
    s.sum_normal_force += fn;
    ++s.wall_contacts;
    s.sum_overlap += delta;
    s.sum_radius += r[i];
    if (delta > s.max_overlap_ratio * r[i]) {
      s.max_overlap_ratio = delta / r[i];
      s.max_overlap_particle = static_cast<long>(i);
    }
    return fn;
  };
  // The left, right and bottom walls, in this order: only the particles near each at the last
  // build (index_walls); a particle's wall forces add in the order left, right, bottom, plate.
  const double width = W.width, py = plate_.y, pv = plate_.v;
  for (std::size_t side = 0; side < 3; ++side) {
    const std::vector<std::int32_t>& near = wall_near_[side];
    double* hist = ftw_[side].data();
    const double nx = side == 0 ? -1.0 : (side == 1 ? 1.0 : 0.0), ny = side == 2 ? -1.0 : 0.0;
    for (auto q = std::lower_bound(near.begin(), near.end(), static_cast<std::int32_t>(i0));
         q != near.end() && static_cast<std::size_t>(*q) < i1; ++q) {
      const auto i = static_cast<std::size_t>(*q);
      const double delta = side == 0 ? r[i] - x[i] : (side == 1 ? r[i] - (width - x[i]) : r[i] - y[i]);
      if (delta > 0.0) wall(i, delta, nx, ny, 0.0, 0.0, hist[i]);
      else hist[i] = 0.0;
    }
  }
  double* hp = ftw_[3].data();  // the plate moves: every particle is looked at
  const bool plate = plate_.active;
  for (std::size_t i = i0; i < i1; ++i) {
    if (plate) {
      const double delta = r[i] - (py - y[i]);
      if (delta > 0.0) plate_force += wall(i, delta, 0.0, 1.0, pv, pdv, hp[i]);
      else hp[i] = 0.0;
    }
  }
}
// ---------------------------------------------------------------------------------------------
// Neighbour search: cell list (cell = largest diameter + skin) -> Verlet list of pairs i < j
// closer than r_i + r_j + skin, sorted by (i, j). The tangential history of pairs present in
// both the old and the new list is carried over (merge of two sorted lists: deterministic).
void Engine::build_neighbours() {
  const std::size_t n = p_.size();
  need_build_ = false;
  if (n <= params_.all_pairs_max) {  // e.g. the two-particle column: all pairs, built once, never searched again
    all_pairs_ = true;
    std::vector<std::int32_t> all_i, all_j;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        all_i.push_back(static_cast<std::int32_t>(i));
        all_j.push_back(static_cast<std::int32_t>(j));
      }
    adopt_pairs(std::move(all_i), std::move(all_j));
    return;
  }
  if (first_non_finite() >= 0) {  // the guards report it; keep the old list
    if (chunk_pairs_.empty()) index_pairs();
    return;
  }
  double xmin = p_.x[0], xmax = xmin, ymin = p_.y[0], ymax = ymin, r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, p_.x[i]);
    xmax = std::max(xmax, p_.x[i]);
    ymin = std::min(ymin, p_.y[i]);
    ymax = std::max(ymax, p_.y[i]);
    r_max = std::max(r_max, p_.r[i]);
  }
  double cell = 2.0 * r_max + skin_;
  // A particle thrown far away must not make the grid huge: at most ~4 cells per particle.
  while (((xmax - xmin) / cell + 1) * ((ymax - ymin) / cell + 1) > 4.0 * static_cast<double>(n) + 16.0) cell *= 2.0;
  const long ncx = static_cast<long>((xmax - xmin) / cell) + 1, ncy = static_cast<long>((ymax - ymin) / cell) + 1;
  std::vector<std::int32_t> cell_of(n);
  cell_start_.assign(static_cast<std::size_t>(ncx * ncy + 1), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = std::min(ncx - 1, static_cast<long>((p_.x[i] - xmin) / cell));
    const long cy = std::min(ncy - 1, static_cast<long>((p_.y[i] - ymin) / cell));
    cell_of[i] = static_cast<std::int32_t>(cy * ncx + cx);
    ++cell_start_[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.assign(n, 0);
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] =
        static_cast<std::int32_t>(i);
  }
  std::vector<std::int32_t> new_i, new_j, cand;
  new_i.reserve(pi_.size() + n);
  new_j.reserve(pj_.size() + n);
  for (std::size_t i = 0; i < n; ++i) {
    const long c = cell_of[i], cx = c % ncx, cy = c / ncx;
    cand.clear();
    for (long yy = std::max(0L, cy - 1); yy <= std::min(ncy - 1, cy + 1); ++yy)
      for (long xx = std::max(0L, cx - 1); xx <= std::min(ncx - 1, cx + 1); ++xx) {
        const std::size_t cc = static_cast<std::size_t>(yy * ncx + xx);
        for (std::int32_t q = cell_start_[cc]; q < cell_start_[cc + 1]; ++q) {
          const std::int32_t j = cell_items_[static_cast<std::size_t>(q)];
          if (j <= static_cast<std::int32_t>(i)) continue;
          const double dx = p_.x[static_cast<std::size_t>(j)] - p_.x[i], dy = p_.y[static_cast<std::size_t>(j)] - p_.y[i];
          const double cut = p_.r[i] + p_.r[static_cast<std::size_t>(j)] + skin_;
          if (dx * dx + dy * dy < cut * cut) cand.push_back(j);
        }
      }
    std::sort(cand.begin(), cand.end());
    for (const std::int32_t j : cand) {
      new_i.push_back(static_cast<std::int32_t>(i));
      new_j.push_back(j);
    }
  }
  adopt_pairs(std::move(new_i), std::move(new_j));
}

// The new list replaces the old; the tangential history of pairs present in both is carried over
// (merge of two sorted lists: deterministic).
void Engine::adopt_pairs(std::vector<std::int32_t> new_i, std::vector<std::int32_t> new_j) {
  std::vector<double> new_ft(new_i.size(), 0.0);
  for (std::size_t a = 0, b = 0; a < new_i.size() && b < pi_.size();) {
    if (pi_[b] < new_i[a] || (pi_[b] == new_i[a] && pj_[b] < new_j[a])) {
      ++b;
    } else if (pi_[b] == new_i[a] && pj_[b] == new_j[a]) {
      new_ft[a++] = ft_[b++];
    } else {
      ++a;
    }
  }
  pi_ = std::move(new_i);
  pj_ = std::move(new_j);
  ft_ = std::move(new_ft);
  index_pairs();
  index_walls();
  xb_ = p_.x;
  yb_ = p_.y;
  rb_ = p_.r;
  max_growth_ = 0.0;
  ++builds_;
}

// The list by particle: where pass 2 finds each particle's side of its pairs. Particle i's entries
// are incidence_[incidence_start_[i] .. incidence_start_[i+1]): 2 c for a pair (i, j), 2 c + 1 for
// a pair (h, i), in increasing c (the pairs (h, i), h < i, come before the pairs (i, j)).
void Engine::index_pairs() {
  const std::size_t n = p_.size(), np = pi_.size();
  incidence_start_.assign(n + 1, 0);
  for (std::size_t c = 0; c < np; ++c) {
    ++incidence_start_[static_cast<std::size_t>(pi_[c]) + 1];
    ++incidence_start_[static_cast<std::size_t>(pj_[c]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) incidence_start_[i + 1] += incidence_start_[i];
  incidence_.resize(2 * np);
  chunk_pairs_.assign(blocks_of(n, kChunk) + 1, 0);
  for (std::size_t c = 0; c < np; ++c) ++chunk_pairs_[static_cast<std::size_t>(pi_[c]) / kChunk + 1];
  for (std::size_t k = 1; k < chunk_pairs_.size(); ++k) chunk_pairs_[k] += chunk_pairs_[k - 1];
  chunk_blocks_.assign(chunk_pairs_.size(), 0);
  for (std::size_t k = 1; k < chunk_blocks_.size(); ++k)
    chunk_blocks_[k] = chunk_blocks_[k - 1] + blocks_of(chunk_pairs_[k] - chunk_pairs_[k - 1], kPairBlock);
  std::vector<std::int32_t> fill(incidence_start_.begin(), incidence_start_.end() - 1);
  for (std::size_t c = 0; c < np; ++c) {  // c increasing: each particle's entries in pair order
    incidence_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pi_[c])]++)] = static_cast<std::int32_t>(2 * c);
    incidence_[static_cast<std::size_t>(fill[static_cast<std::size_t>(pj_[c])]++)] = static_cast<std::int32_t>(2 * c + 1);
  }
  // The earliest chunk whose pass 1 a particle block's pass 2 reads: that of the smallest pi among
  // its particles' pairs (pairs are sorted by pi, so the first entry of each particle is its smallest).
  block_low_chunk_.assign(blocks_of(n, kParticleBlock), 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t low = i / kChunk;
    if (incidence_start_[i] < incidence_start_[i + 1])
      low = std::min(low, static_cast<std::size_t>(pi_[static_cast<std::size_t>(incidence_[static_cast<std::size_t>(incidence_start_[i])] >> 1)]) / kChunk);
    std::size_t& b = block_low_chunk_[i / kParticleBlock];
    b = i % kParticleBlock == 0 ? low : std::min(b, low);
  }
}

// The particles that may touch the left, right and bottom walls before the next build: those
// within a skin of them now (until then every particle moves and grows by less than skin/2). With
// every pair listed (a few particles, never searched again), every particle.
void Engine::index_walls() {
  const Walls& W = params_.walls;
  const double reach = all_pairs_ ? std::numeric_limits<double>::infinity() : skin_;
  for (auto& near : wall_near_) near.clear();
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double x = p_.x[i], y = p_.y[i], r = p_.r[i];
    const auto id = static_cast<std::int32_t>(i);
    if (W.left && x - r < reach) wall_near_[0].push_back(id);
    if (W.right && W.width - x - r < reach) wall_near_[1].push_back(id);
    if (W.bottom && y - r < reach) wall_near_[2].push_back(id);
  }
}

// ---------------------------------------------------------------------------------------------
Measures Engine::measure() const {
  const std::size_t n = p_.size();
  double ke = 0.0, net = 0.0, top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    ke += 0.5 * p_.m[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
    if (p_.inv_I[i] > 0) ke += 0.5 * p_.omega[i] * p_.omega[i] / p_.inv_I[i];
    const double Fx = p_.fx[i] + p_.m[i] * params_.gx, Fy = p_.fy[i] + p_.m[i] * params_.gy;
    net += std::sqrt(Fx * Fx + Fy * Fy);
    top = std::max(top, p_.y[i] + p_.r[i]);
  }
  Measures out{};
  const long contacts = stats_.pair_contacts + stats_.wall_contacts;
  double ub = contacts > 0 && stats_.sum_normal_force > 0
                  ? (net / static_cast<double>(n)) / (stats_.sum_normal_force / static_cast<double>(contacts))
                  : std::numeric_limits<double>::infinity();
  if (plate_.active) {
    ke += 0.5 * plate_.mass * plate_.v * plate_.v;
    if (plate_.load > 0) ub = std::max(ub, std::abs(plate_.contact_force - plate_.load) / plate_.load);
  }
  out.kinetic_energy = ke;
  out.unbalanced_force = ub;
  out.max_overlap_ratio = stats_.max_overlap_ratio;
  out.coordination = 2.0 * static_cast<double>(stats_.pair_contacts) / static_cast<double>(n);
  out.plate_gap = plate_.active ? plate_.y - top : 0.0;
  return out;
}

double Engine::normal_elastic_energy() const {
  auto energy = [&](double kc, double rstar, double delta) {
    return with_contact_law(params_.law, [&](auto law) { return law.energy(kc, rstar, delta); });
  };
  double e = 0.0;
  for (std::size_t c = 0; c < pi_.size(); ++c) {
    const auto i = static_cast<std::size_t>(pi_[c]), j = static_cast<std::size_t>(pj_[c]);
    const double d = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]), rs = p_.r[i] + p_.r[j];
    if (d < rs) e += energy(harmonic(p_.k[i], p_.k[j]), p_.r[i] * p_.r[j] / rs, rs - d);
  }
  const Walls& W = params_.walls;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double kc = W.k > 0 ? harmonic(p_.k[i], W.k) : p_.k[i];
    const double ov[4] = {W.left ? p_.r[i] - p_.x[i] : 0.0, W.right ? p_.r[i] - (W.width - p_.x[i]) : 0.0,
                          W.bottom ? p_.r[i] - p_.y[i] : 0.0, plate_.active ? p_.r[i] - (plate_.y - p_.y[i]) : 0.0};
    for (double delta : ov)
      if (delta > 0) e += energy(kc, p_.r[i], delta);
  }
  return e;
}

long Engine::first_non_finite() const {
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!std::isfinite(p_.x[i]) || !std::isfinite(p_.y[i]) || !std::isfinite(p_.vx[i]) || !std::isfinite(p_.vy[i]) ||
        !std::isfinite(p_.omega[i]))
      return static_cast<long>(i);
  return -1;
}

long Engine::fastest_particle() const {
  long best = -1;
  double v2 = -1;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double s = p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i];
    if (s > v2) {
      v2 = s;
      best = static_cast<long>(i);
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// The loops for the features the scene uses. Frictionless: no tangential code in the force loop
// and no rotation in the kick (nothing exerts a torque, so nothing can spin up). Defined last, below
// every loop's template, so that every compiler instantiates the loops whose addresses it takes.
void Engine::select_force_loop() {
  const bool friction = params_.mu > 0 || params_.mu_wall > 0;
  forces_ = with_contact_law(params_.law, [friction](auto law) -> ForceLoop {
    using Law = decltype(law);
    return friction ? &Engine::forces<Law, true> : &Engine::forces<Law, false>;
  });
  if (!friction) std::fill(p_.torque.begin(), p_.torque.end(), 0.0);  // no stale torque from a frictional phase
  const bool gravity = params_.gx != 0.0 || params_.gy != 0.0, local = params_.local_damping > 0.0;
  using Pick = void (Engine::*)();
  static constexpr Pick table[8] = {
      &Engine::pick_kicks<false, false, false>, &Engine::pick_kicks<false, false, true>,
      &Engine::pick_kicks<false, true, false>,  &Engine::pick_kicks<false, true, true>,
      &Engine::pick_kicks<true, false, false>,  &Engine::pick_kicks<true, false, true>,
      &Engine::pick_kicks<true, true, false>,   &Engine::pick_kicks<true, true, true>};
  (this->*table[4 * int(gravity) + 2 * int(local) + int(friction)])();
}

template <bool Gravity, bool LocalDamping, bool Rotation>
void Engine::pick_kicks() {
  kick_first_ = &Engine::kick<Gravity, LocalDamping, Rotation, true>;
  kick_second_ = &Engine::kick<Gravity, LocalDamping, Rotation, false>;
}

}  // namespace swelldem::dem
