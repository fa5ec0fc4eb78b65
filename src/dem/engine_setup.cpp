// The DEM engine's construction, state, settings and time step (the loops: engine.cpp and
// engine_3d.hpp). See include/swelldem/dem/engine.hpp.
#include "swelldem/dem/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "swelldem/dem/widest_simd.hpp"
#include "swelldem/distribute/parallel.hpp"
#include "swelldem/error.hpp"
#include "swelldem/material.hpp"

namespace swelldem::dem {

// Thread t of T: its chunks [k0, k1), the same in every particle-wise loop and in the 2D force loop.
std::pair<std::size_t, std::size_t> Engine::thread_chunks(int t, int T) const {
  return share_of(blocks_of(p_.size(), list_.chunk), t, T);
}

std::pair<std::size_t, std::size_t> Engine::particle_range(int t, int T) const {
  const std::size_t n = p_.size();
  const auto t_ = static_cast<std::size_t>(t);
  const bool split_3d = p_.dimension == 3 && force_chunks_.size() == static_cast<std::size_t>(T) + 1;
  const auto [k0, k1] = split_3d ? std::pair{force_chunks_[t_], force_chunks_[t_ + 1]} : thread_chunks(t, T);
  return {std::min(n, k0 * list_.chunk), std::min(n, k1 * list_.chunk)};
}

int engine_threads(int requested, std::size_t n, int dimension) {
  if (requested < 0) throw InputError("invalid DEM parameters: threads must be >= 0 (0 = automatic)");
  if (requested > 0) return requested;
  const std::size_t pays = dimension == 3 ? kAutoThreadsMinParticles3 : kAutoThreadsMinParticles;
  return n >= pays && !in_parallel_runs() ? default_threads() : 1;
}

Engine::Engine(const EngineParams& params, Particles particles) : params_(params), p_(std::move(particles)) {
  check_particles();
  eta_ = damping_for_restitution(params_.law, params_.restitution);
  kappa_ = kappa(params_.nu);
  const double d_max = 2.0 * *std::max_element(p_.r.begin(), p_.r.end());
  skin_ = params_.skin > 0 ? params_.skin : 0.15 * d_max;
  const std::size_t width = p_.dimension == 3 ? 3 : 1;  // tangential history values per contact
  for (auto& h : ftw_) h.assign(width * p_.size(), 0.0);
  list_.chunk = p_.dimension == 3 ? kChunk3 : kChunk;
  team_ = WorkerTeam(engine_threads(params_.threads, p_.size(), p_.dimension));
  select_force_loop();
  dvx_.assign(p_.size(), 0.0);
  dvy_.assign(p_.size(), 0.0);
  if (p_.dimension == 3) dvz_.assign(p_.size(), 0.0);
  materials_changed();
}

Engine::Engine(const EngineParams& params, EngineState st) : Engine(params, std::move(st.particles)) {
  const std::size_t n = p_.size(), width = p_.dimension == 3 ? 3 : 1;  // history values per contact
  auto need = [](bool ok, const std::string& why) {
    if (!ok) throw InputError("invalid engine state: " + why);
  };
  need(st.pair_i.size() == st.pair_j.size() && width * st.pair_i.size() == st.pair_ft.size(),
       "the pair history arrays differ in length");
  for (std::size_t c = 0; c < st.pair_i.size(); ++c) {
    const auto i = st.pair_i[c], j = st.pair_j[c];
    need(i >= 0 && i < j && static_cast<std::size_t>(j) < n, fmt::format("pair {} ({}, {}) is not i < j < {}", c, i, j, n));
    need(c == 0 || st.pair_i[c - 1] < i || (st.pair_i[c - 1] == i && st.pair_j[c - 1] < j),
         fmt::format("pair {} ({}, {}) is out of order", c, i, j));
    for (std::size_t k = 0; k < width; ++k)
      need(std::isfinite(st.pair_ft[width * c + k]), fmt::format("pair {} has a non-finite history", c));
  }
  for (auto& h : st.wall_ft) {
    need(h.size() == width * n, width == 1 ? "a wall history does not have one value per particle"
                                           : "a wall history does not have three values per particle");
    for (double f : h) need(std::isfinite(f), "a wall history value is not finite");
  }
  need(std::isfinite(st.time) && st.time >= 0 && st.steps >= 0, "time and step count must be finite and >= 0");
  plate_ = st.plate;
  time_ = st.time;
  steps_ = st.steps;
  list_.pi = std::move(st.pair_i);
  list_.pj = std::move(st.pair_j);
  list_.ft = std::move(st.pair_ft);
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
  need(std::isfinite(q.gx) && std::isfinite(q.gy) && std::isfinite(q.gz), "gravity must be finite");
  need(p_.dimension == 2 || p_.dimension == 3, "the dimension must be 2 or 3");
  need(p_.dimension == 3 || (q.gz == 0.0 && !q.walls.cylinder), "gz and the cylinder are for 3D particles only");
  need(!(q.walls.cylinder && (q.walls.left || q.walls.right)), "the cylinder takes the place of the side walls");
  need(!q.walls.cylinder || q.walls.width > 0, "the cylinder needs a diameter (width) > 0");
  const std::size_t n = p_.size();
  need(n >= 1, "at least one particle");
  for (const auto* v : p_.arrays()) need(v->size() == n, "the particle arrays differ in length");
  for (std::size_t i = 0; i < n; ++i)
    need(p_.r[i] > 0 && p_.m[i] > 0 && p_.k[i] > 0, fmt::format("particle {} needs r, m, k > 0", i));
  if (q.walls.left || q.walls.right || q.walls.bottom || q.walls.cylinder)
    need(q.walls.k > 0, "wall stiffness must be > 0");
}

EngineState Engine::state() const {
  EngineState s;
  s.particles = p_;
  for (auto* v : {&s.particles.fx, &s.particles.fy, &s.particles.torque, &s.particles.fz, &s.particles.torque_x,
                  &s.particles.torque_y})
    std::fill(v->begin(), v->end(), 0.0);
  s.plate = plate_;
  s.time = time_;
  s.steps = steps_;
  if (p_.dimension == 3) {
    for (std::size_t c = 0; c < list_.size(); ++c)
      if (list_.ft[3 * c] != 0.0 || list_.ft[3 * c + 1] != 0.0 || list_.ft[3 * c + 2] != 0.0) {
        s.pair_i.push_back(list_.pi[c]);
        s.pair_j.push_back(list_.pj[c]);
        s.pair_ft.insert(s.pair_ft.end(), list_.ft.begin() + static_cast<long>(3 * c), list_.ft.begin() + static_cast<long>(3 * c + 3));
      }
  } else {
    for (std::size_t c = 0; c < list_.ft.size(); ++c)
      if (list_.ft[c] != 0.0) {
        s.pair_i.push_back(list_.pi[c]);
        s.pair_j.push_back(list_.pj[c]);
        s.pair_ft.push_back(list_.ft[c]);
      }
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

namespace {
// The smallest and largest of a[0 .. n) and the largest a[i] - b[i] (0 if none is larger), in
// eight independent lanes, then across them: the same value in any order. extreme() keeps its lanes
// in an array, which GCC 12 compiles into scalar selects; it runs when a caller changed the
// materials without their extremes (construction, the walls' stiffness), not per step.
constexpr std::size_t kLanes = 8;
template <class Better>
double extreme(const double* __restrict a, std::size_t n, double start, Better better) {
  double lane[kLanes];
  for (double& v : lane) v = start;
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lane[l] = better(a[i + l], lane[l]) ? a[i + l] : lane[l];
  for (; i < n; ++i) lane[0] = better(a[i], lane[0]) ? a[i] : lane[0];
  double e = start;
  for (double v : lane) e = better(v, e) ? v : e;
  return e;
}
double lowest(const double* a, std::size_t n) {
  return extreme(a, n, std::numeric_limits<double>::infinity(), [](double x, double y) { return x < y; });
}
double highest(const double* a, std::size_t n) {
  return extreme(a, n, 0.0, [](double x, double y) { return x > y; });
}
// The scan after every growth step: its eight lanes are one vector of the compiler's (GCC and
// Clang), one maximum instruction per eight particles.
typedef double Lanes8 __attribute__((vector_size(kLanes * sizeof(double))));
SWELLDEM_INLINE inline double highest_difference(const double* __restrict a, const double* __restrict b, std::size_t n) {
  Lanes8 lane = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    Lanes8 ai, bi;
    std::memcpy(&ai, a + i, sizeof ai);
    std::memcpy(&bi, b + i, sizeof bi);
    const Lanes8 d = ai - bi;
    lane = d > lane ? d : lane;
  }
  double e = 0.0;
  for (; i < n; ++i) e = std::max(e, a[i] - b[i]);
  for (std::size_t l = 0; l < kLanes; ++l) e = std::max(e, lane[l]);
  return e;
}
}  // namespace

Engine::MaterialExtremes Engine::extremes_of(const Particles& p) {
  const std::size_t n = p.size();
  return {lowest(p.m.data(), n), highest(p.k.data(), n), lowest(p.r.data(), n), highest(p.r.data(), n)};
}

void Engine::materials_changed() { materials_changed(extremes_of(p_)); }

void Engine::materials_changed(const MaterialExtremes& e) {
  const std::size_t n = p_.size();
  double growth = 0.0;
  if (list_.rb.size() == n) {
    std::vector<double> parts(static_cast<std::size_t>(team_.size()), 0.0);
    auto scan = [&](int t, std::size_t i0, std::size_t i1) {  // a maximum: the same whatever the parts
      with_widest_simd([&]() SWELLDEM_INLINE {
        parts[static_cast<std::size_t>(t)] = highest_difference(p_.r.data() + i0, list_.rb.data() + i0, i1 - i0);
      });
    };
    for_particles(scan);
    growth = *std::max_element(parts.begin(), parts.end());
  }
  m_min_ = e.m_min;
  list_.max_growth = growth;
  // Floor of k_n,max: the stiffest possible wall contact (largest radius, stiffest particle, wall) at a small overlap.
  const double kc = contact_stiffness(e.k_max, std::max(e.k_max, params_.walls.k));
  const double delta = params_.dt_floor_overlap * e.r_min;
  kn_floor_ = with_contact_law(params_.law, [&](auto law) { return law.normal(kc, e.r_max, delta).stiffness; });
}

void Engine::set_gravity(double gx, double gy, double gz) {
  if (!(std::isfinite(gx) && std::isfinite(gy) && std::isfinite(gz)))
    throw InputError("invalid DEM parameters: gravity must be finite");
  if (gz != 0.0 && p_.dimension != 3) throw InputError("invalid DEM parameters: gz is for 3D particles only");
  params_.gx = gx;
  params_.gy = gy;
  params_.gz = gz;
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
  const int t = engine_threads(threads, p_.size(), p_.dimension);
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
// The measures of the state (measures.hpp) and the particle queries (bodies.hpp).
Measures Engine::measure() const { return dem::measure(p_, plate_, stats_, params_.gx, params_.gy, params_.gz); }

double Engine::normal_elastic_energy() const {
  return dem::normal_elastic_energy(params_.law, p_, list_, params_.walls, plate_);
}

long Engine::first_non_finite() const { return dem::first_non_finite(p_); }

long Engine::fastest_particle() const { return dem::fastest_particle(p_); }


}  // namespace swelldem::dem
