// The DEM engine's loops: velocity-Verlet integrator and the force loop (each contact's kinematics
// handed to the law), the 2D layer's here and the 3D cell's in engine_3d.hpp; the scheduling of the
// force loop over chunks and threads is shared. See include/swelldem/dem/engine.hpp.
#include "swelldem/dem/engine.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "swelldem/dem/widest_simd.hpp"
#include "swelldem/error.hpp"
#include "swelldem/material.hpp"
#include "swelldem/distribute/parallel.hpp"

namespace swelldem::dem {

namespace {
inline double sgn(double v) { return (v > 0.0 ? 1.0 : 0.0) - (v < 0.0 ? 1.0 : 0.0); }  // branch-free
}  // namespace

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
  build_list_if_needed();
  dt_ = 0.0;  // first evaluation: no tangential increment
  sums_zeroed_ = false;
  (this->*forces_)();
  estimate_dt();
  forces_valid_ = true;
}

// The Verlet list built again when a particle moved too far (the drift's check) or the plate did
// (checked here, so also when a caller moved it).
void Engine::build_list_if_needed() {
  if (list_.need_build || list_.plate_moved(plate_, skin_))
    list_.build(p_, params_.walls, plate_, skin_, params_.all_pairs_max);
}

void Engine::step() {
  evaluate_forces();
  const double h = dt_;
  (this->*kick_drift_)(h);
  build_list_if_needed();
  (this->*forces_)();
  sums_zeroed_ = false;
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

// A block's statistics summed in 8 lanes (lane l takes pairs c0 + l, c0 + l + 8, ...), the lanes
// then added in order: a fixed order whatever the vector width. `first` of the largest ratio: the
// first pair in pair order that has it.
struct Lanes {
  double fn[8] = {}, delta[8] = {}, half_rs[8] = {}, kn[8] = {}, ratio[8] = {};
  std::int64_t count[8] = {}, first[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
};
template <class Arrays>  // PairArrays, TouchingStats3
SWELLDEM_INLINE inline void add_lanes(Lanes& L, std::size_t c, std::size_t lanes, const Arrays& a) {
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
template <class Arrays>
SWELLDEM_INLINE inline ContactStats pair_statistics(std::size_t c0, std::size_t c1, const Arrays a) {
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

// One wall contact of particle i (radius r, overlap delta, normal force fn, stiffness kn) added to
// a block's statistics, in the 2D layer's and the 3D cell's wall loops alike.
SWELLDEM_INLINE inline void add_wall_contact(ContactStats& s, std::size_t i, double r, double delta, double fn,
                                             double kn) {
  s.kn_max = std::max(s.kn_max, kn);
  s.sum_normal_force += fn;
  ++s.wall_contacts;
  s.sum_overlap += delta;
  s.sum_radius += r;
  if (delta > s.max_overlap_ratio * r) {
    s.max_overlap_ratio = delta / r;
    s.max_overlap_particle = static_cast<long>(i);
  }
}

// The statistics of the pairs' blocks in order, then of the walls' blocks in order; the plate's force.
ContactStats block_totals(const std::vector<ContactStats>& pair_blocks, const std::vector<ContactStats>& wall_blocks,
                          const std::vector<double>& plate_blocks, double& plate_force) {
  ContactStats s;
  for (const ContactStats& b : pair_blocks) add_block(s, b);
  plate_force = 0.0;
  for (std::size_t b = 0; b < wall_blocks.size(); ++b) {
    add_block(s, wall_blocks[b]);
    plate_force += plate_blocks[b];
  }
  return s;
}

}  // namespace
}  // namespace swelldem::dem

#include "engine_3d.hpp"  // the 3D cell's loops (kick, drift, pass 1 and pass 2)

namespace swelldem::dem {

template <int Dim, bool Gravity, bool LocalDamping, bool Rotation, bool First>
void Engine::kick(double h) {
  const double alpha = params_.local_damping;
  auto particles = [&](int, std::size_t i0, std::size_t i1) {
    with_widest_simd([&]() SWELLDEM_INLINE {
      if constexpr (Dim == 2)
        kick_particles<Gravity, LocalDamping, Rotation, First>(
            i1 - i0, p_.vx.data() + i0, p_.vy.data() + i0, p_.omega.data() + i0, p_.fx.data() + i0,
            p_.fy.data() + i0, p_.torque.data() + i0, p_.m.data() + i0, p_.inv_m.data() + i0, p_.inv_I.data() + i0,
            dvx_.data() + i0, dvy_.data() + i0, params_.gx, params_.gy, alpha, h);
      else
        kick_particles_3d<Gravity, LocalDamping, Rotation, First>(i0, i1, p_, dvx_, dvy_, dvz_,
                                                                  {params_.gx, params_.gy, params_.gz}, alpha, h);
    });
  };
  for_particles(particles);
  kick_plate<LocalDamping, First>(h);
}

template <bool LocalDamping, bool First>
void Engine::kick_plate(double h) {
  if (!plate_.active) return;
  // The plate is weightless: only the load and the particles act on it.
  double F = plate_.contact_force - plate_.load;
  if constexpr (LocalDamping) F -= params_.local_damping * std::abs(F) * sgn(plate_.v);
  const double a = F / plate_.mass * h;
  plate_.v += a;
  if constexpr (First) plate_dv_ = a;
}

namespace {
// The particle half of a drift; returns true when a particle moved `reach` or more from where the
// Verlet list was built (or is not finite).
SWELLDEM_INLINE inline bool drift_particles(std::size_t n, double* __restrict x, double* __restrict y,
                                            const double* __restrict vx, const double* __restrict vy,
                                            const double* __restrict xb, const double* __restrict yb, double reach,
                                            double h) {
  const double reach2 = reach * reach;
  std::size_t far = 0;  // a count, not a flag: an integer sum vectorises, an or of bools does not
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += vx[i] * h;
    y[i] += vy[i] * h;
    const double dx = x[i] - xb[i], dy = y[i] - yb[i];
    far += !(dx * dx + dy * dy < reach2);
  }
  return far > 0;
}
}  // namespace

void Engine::drift(double h) {
  const bool three = p_.dimension == 3;
  if (plate_.active) plate_.y += plate_.v * h;
  if (list_.all_pairs) {  // a few particles: every pair is in the list, no displacement tracking, no search ever
    for (std::size_t i = 0; i < p_.size(); ++i) {
      p_.x[i] += p_.vx[i] * h;
      p_.y[i] += p_.vy[i] * h;
      if (three) p_.z[i] += p_.vz[i] * h;
    }
    return;
  }
  // Verlet list valid while every particle moved + grew less than skin/2 since the build.
  const double reach = 0.5 * skin_ - list_.max_growth;
  std::atomic<bool> far{!(reach > 0.0)};
  auto particles = [&](int, std::size_t i0, std::size_t i1) {
    const bool moved =
        three ? drift_particles_3d(i1 - i0, p_.x.data() + i0, p_.y.data() + i0, p_.z.data() + i0, p_.vx.data() + i0,
                                   p_.vy.data() + i0, p_.vz.data() + i0, list_.xb.data() + i0, list_.yb.data() + i0,
                                   list_.zb.data() + i0, reach, h)
              : drift_particles(i1 - i0, p_.x.data() + i0, p_.y.data() + i0, p_.vx.data() + i0, p_.vy.data() + i0,
                                list_.xb.data() + i0, list_.yb.data() + i0, reach, h);
    if (moved) far.store(true, std::memory_order_relaxed);
  };
  for_particles(particles);
  if (far.load(std::memory_order_relaxed)) list_.need_build = true;
}

// The first half kick and the drift: v(t + dt/2), then x(t + dt). In 3D one pass does both, block
// by block, so that the drift reads the velocities the kick has just written while they are in the
// first-level cache; it also sets the force and torque sums to zero (the kick read them for the
// last time, the force loop adds to them next). Each particle gets the operations of the kick and
// the drift apart, so the same bits.
template <int Dim, bool Gravity, bool LocalDamping, bool Rotation>
void Engine::kick_drift(double h) {
  if (Dim == 2 || list_.all_pairs) {
    kick<Dim, Gravity, LocalDamping, Rotation, true>(0.5 * h);
    drift(h);
    return;
  }
  constexpr std::size_t kBlock = 256;  // particles: their kicked arrays fit the first-level cache
  const double alpha = params_.local_damping, reach = 0.5 * skin_ - list_.max_growth;
  const Vec3 g{params_.gx, params_.gy, params_.gz};
  std::atomic<bool> far{!(reach > 0.0)};
  auto particles = [&](int, std::size_t first, std::size_t last) {
    bool moved = false;
    for (std::size_t i0 = first; i0 < last; i0 += kBlock) {
      const std::size_t i1 = std::min(last, i0 + kBlock);
      with_widest_simd([&]() SWELLDEM_INLINE {
        kick_particles_3d<Gravity, LocalDamping, Rotation, true>(i0, i1, p_, dvx_, dvy_, dvz_, g, alpha, 0.5 * h);
        moved |= drift_particles_3d(i1 - i0, p_.x.data() + i0, p_.y.data() + i0, p_.z.data() + i0, p_.vx.data() + i0,
                                    p_.vy.data() + i0, p_.vz.data() + i0, list_.xb.data() + i0, list_.yb.data() + i0,
                                    list_.zb.data() + i0, reach, h);
        zero_sums_3d<Rotation>(i0, i1, p_);
      });
    }
    if (moved) far.store(true, std::memory_order_relaxed);
  };
  for_particles(particles);
  kick_plate<LocalDamping, true>(0.5 * h);
  if (plate_.active) plate_.y += plate_.v * h;
  if (far.load(std::memory_order_relaxed)) list_.need_build = true;
  sums_zeroed_ = true;
}

// ---------------------------------------------------------------------------------------------
// Force loop. For every pair of the Verlet list and every wall: the contact's kinematics (overlap,
// normal, approach and slip rates), and the law's interaction (Law::interact: normal force, damping,
// tangential spring with Coulomb cap). Forces on i from j: -F_n n + F_t t, n from i to j,
// t = (-n_y, n_x). Tangential history ft = force along t.
//   pass 1, per block of pairs: pair_forces, each pair on its own and branch-free (a pair not
//     touching computes and discards), writing only its own results; then pair_statistics,
//     the block's sums in 8 fixed lanes. Both vectorise; blocks go to threads at will.
//   pass 2, per block of particles: pair_sums, each particle sums the forces its pairs exert on
//     it in pair order (the order a scatter in pair order would add them), then wall_forces, its
//     walls and the plate.
// Both passes go chunk by chunk of list_.chunk particles: pass 1 on the chunk's pairs (i, j), then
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
// Pass 1: the kinematics of each pair (i, j) -- overlap, normal n from i to j, approach and slip
// rates -- handed to the law (Law::interact: normal force, damping, tangential spring and cap).
template <class Law, bool Friction>
SWELLDEM_INLINE inline void pair_forces(std::size_t c0, std::size_t c1, const PairArrays a, const ContactCoefficients q) {
  SWELLDEM_NO_PAIR_OVERLAP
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
    // -d(delta)/dt at the end of the step (predicted), for the damping
    const double vn = (a.vx[j] - a.vx[i] + a.dvx[j] - a.dvx[i]) * nx + (a.vy[j] - a.vy[i] + a.dvy[j] - a.dvy[i]) * ny;
    const double ai = a.r[i] - 0.5 * delta, aj = a.r[j] - 0.5 * delta;  // lever arms to the contact plane
    const double tx = -ny, ty = nx;
    double vt = 0.0;
    if constexpr (Friction) vt = (a.vx[j] - a.vx[i]) * tx + (a.vy[j] - a.vy[i]) * ty - (a.w[i] * ai + a.w[j] * aj);
    const ContactForce f =
        Law::template interact<Friction>({touch, kc, rstar, mstar, delta, vn, vt}, q, Friction ? a.ft[c] : 0.0);
    double fxi = -f.normal * nx, fyi = -f.normal * ny;
    if constexpr (Friction) {
      fxi += f.tangential * tx;
      fyi += f.tangential * ty;
      a.ft[c] = touch ? f.tangential : 0.0;
      a.t[2 * c] = touch ? ai * f.tangential : 0.0;
      a.t[2 * c + 1] = touch ? aj * f.tangential : 0.0;
    }
    a.fx[c] = touch ? fxi : 0.0;
    a.fy[c] = touch ? fyi : 0.0;
    const std::size_t b = c - c0;
    a.fn[b] = f.normal;
    a.delta[b] = delta;
    a.kn[b] = touch ? f.stiffness : 0.0;
    a.half_rs[b] = touch ? 0.5 * rs : 0.0;
    a.ratio[b] = delta / std::min(a.r[i], a.r[j]);  // overlap / smaller radius
  }
}

}  // namespace

template <class Law, bool Friction>
void Engine::forces_2d() {
  const std::size_t n = p_.size(), np = list_.pi.size();
  if (pair_out_.size() != kPairOutputs * np) pair_out_.resize(kPairOutputs * np);
  double* out = pair_out_.data();
  const PairArrays arrays{list_.pi.data(), list_.pj.data(), p_.x.data(),     p_.y.data(),     p_.vx.data(),
                          p_.vy.data(),    p_.omega.data(), p_.r.data(),     p_.k.data(),     p_.inv_m.data(),
                          dvx_.data(),     dvy_.data(),     list_.ft.data(), out,             out + np,
                          out + 2 * np,    nullptr,         nullptr,         nullptr,         nullptr,
                          nullptr};
  const std::size_t scratch = kBlockOutputs * kPairBlock;  // each thread's block statistics scratch
  if (block_scratch_.size() != scratch * static_cast<std::size_t>(team_.size()))
    block_scratch_.assign(scratch * static_cast<std::size_t>(team_.size()), 0.0);
  const ContactCoefficients coefficients{eta_, kappa_, params_.mu, dt_};
  // Chunk k holds particles [k C, (k+1) C) (C = list_.chunk) and their pairs (i, j): pairs
  // [list_.chunk_pairs[k], list_.chunk_pairs[k+1]), in blocks of kPairBlock from the chunk's first pair.
  const std::size_t particle_blocks = blocks_of(n, kParticleBlock);
  pair_stats_.assign(list_.chunk_blocks.back(), ContactStats{});
  wall_stats_.assign(particle_blocks, ContactStats{});
  block_plate_.assign(particle_blocks, 0.0);
  // Thread t takes its chunks (thread_chunks: its particles, the ones its kicks and drift move):
  // pass 1 and pass 2 chunk by chunk. A particle block with a pair in an earlier thread's chunk
  // (list_.block_low_chunk) waits for the second round, after every thread's pass 1, where the
  // waiting blocks are shared out evenly. Two hand-overs per evaluation.
  auto pair_block = [&](PairArrays& a, std::size_t k, std::size_t b) {
    const std::size_t from = list_.chunk_pairs[k] + b * kPairBlock, to = std::min(list_.chunk_pairs[k + 1], from + kPairBlock);
    with_widest_simd([&]() SWELLDEM_INLINE {
      pair_forces<Law, Friction>(from, to, a, coefficients);
      pair_stats_[list_.chunk_blocks[k] + b] = pair_statistics(from, to, a);
    });
  };
  auto particle_block = [&](std::size_t b) {
    const std::size_t i0 = b * kParticleBlock, i1 = std::min(n, (b + 1) * kParticleBlock);
    pair_sums<Friction>(i0, i1);
    wall_forces<Law, Friction>(i0, i1, wall_stats_[b], block_plate_[b]);
  };
  // The particle blocks of chunks [k0, k1).
  auto blocks_of_chunks = [&](std::size_t k0, std::size_t k1) {
    return std::pair{k0 * list_.chunk / kParticleBlock, std::min(particle_blocks, k1 * list_.chunk / kParticleBlock)};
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
      for (std::size_t b = 0; b < list_.chunk_blocks[k + 1] - list_.chunk_blocks[k]; ++b) pair_block(a, k, b);
      const auto [b0, b1] = blocks_of_chunks(k, k + 1);
      for (std::size_t b = b0; b < b1; ++b)
        if (list_.block_low_chunk[b] >= k0) particle_block(b);
    }
  };
  team_.run(own_chunks);
  if (team_.size() > 1) {  // the waiting blocks (the first few of each share but the first), shared out evenly
    waiting_blocks_.clear();
    for (int t = 1; t < team_.size(); ++t) {
      const auto [k0, k1] = thread_chunks(t, team_.size());
      const auto [b0, b1] = blocks_of_chunks(k0, k1);
      for (std::size_t b = b0; b < b1; ++b)
        if (list_.block_low_chunk[b] < k0) waiting_blocks_.push_back(b);
    }
    auto waiting_share = [&](int t, int T) {
      const auto [q0, q1] = share_of(waiting_blocks_.size(), t, T);
      for (std::size_t q = q0; q < q1; ++q) particle_block(waiting_blocks_[q]);
    };
    team_.run(waiting_share);
  }
  stats_ = block_totals(pair_stats_, wall_stats_, block_plate_, plate_.contact_force);
}

// Pass 2 for particles [i0, i1), first part: the sums of their pairs' forces and torques.
template <bool Friction>
void Engine::pair_sums(std::size_t i0, std::size_t i1) {
  const std::size_t np = list_.pi.size();
  const double* __restrict on_x = pair_out_.data();  // pass 1's force on pi of each pair
  const double* __restrict on_y = on_x + np;
  const double* __restrict on_t = on_y + np;  // the torques on pi and pj of each pair
  const std::int32_t* __restrict incidence = list_.incidence.data();
  const std::int32_t* __restrict start = list_.incidence_start.data();
  static constexpr double kSide[2] = {1.0, -1.0};  // a load, not a branch on the side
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
}

// Pass 2, second part: the walls and the plate of particles [i0, i1), with their statistics and
// the plate's force.
template <class Law, bool Friction>
void Engine::wall_forces(std::size_t i0, std::size_t i1, ContactStats& s, double& plate_force) {
  const double *__restrict x = p_.x.data(), *__restrict y = p_.y.data(), *__restrict r = p_.r.data();
  const double *__restrict vx = p_.vx.data(), *__restrict vy = p_.vy.data(), *__restrict w = p_.omega.data();
  const double *__restrict m = p_.m.data(), *__restrict k = p_.k.data();
  const double *__restrict dvx_p = dvx_.data(), *__restrict dvy_p = dvy_.data();
  double *__restrict fx = p_.fx.data(), *__restrict fy = p_.fy.data(), *__restrict tq = p_.torque.data();
  // Walls and plate: n from the particle to the plane, the plane as body j (R* = r_i, m* = m_i).
  const Walls& W = params_.walls;
  const ContactCoefficients q{eta_, kappa_, params_.mu_wall, dt_};
  const double kw = W.k, pdv = plate_dv_;
  auto wall = [&](std::size_t i, double delta, double nx, double ny, double wvy, double wdvy, double& hist) {
    const double kc = W.k > 0 ? contact_stiffness(k[i], kw) : k[i];
    const double dvx = -vx[i], dvy = wvy - vy[i];
    const double vn = (dvx - dvx_p[i]) * nx + (dvy + wdvy - dvy_p[i]) * ny;  // predicted, as for pairs
    const double a = r[i] - delta;  // lever arm to the wall plane
    const double tx = -ny, ty = nx;
    double vt = 0.0;
    if constexpr (Friction) vt = dvx * tx + dvy * ty - w[i] * a;
    const ContactForce f = Law::template interact<Friction>({true, kc, r[i], m[i], delta, vn, vt}, q, hist);
    double fxi = -f.normal * nx, fyi = -f.normal * ny;
    if constexpr (Friction) {
      hist = f.tangential;
      fxi += f.tangential * tx;
      fyi += f.tangential * ty;
      tq[i] += a * f.tangential;
    } else {
      (void)w;
    }
    fx[i] += fxi;
    fy[i] += fyi;
    add_wall_contact(s, i, r[i], delta, f.normal, f.stiffness);
    return f.normal;
  };
  // The planes in order (left, right, bottom, plate: the order a particle's wall forces add in).
  // The neighbour list indexes the particles near each at its build (wall_near).
  std::array<Plane, 4> bodies = planes(W, plate_);
  bodies[3].dvy = pdv;
  for (std::size_t w = 0; w < bodies.size(); ++w) {
    const Plane& pl = bodies[w];
    if (!pl.present) continue;
    // The particles to look at, and the plane's side as a type: the gap offset - sign c is offset - c
    // or offset + c, with no multiplication in the loop. The plane's values are copied in: the loop
    // then keeps them in registers (the stores to the particles' forces cannot alias them).
    auto on_particles = [&, offset = pl.offset, nx = pl.nx(), ny = pl.ny(), vy = pl.vy, dvy = pl.dvy,
                         c = pl.axis == 0 ? x : y, hist = ftw_[w].data()](auto positive) {
      auto contact = [&](std::size_t i) {
        const double delta = r[i] - (decltype(positive)::value ? offset - c[i] : offset + c[i]);
        if (delta > 0.0) {
          const double fn = wall(i, delta, nx, ny, vy, dvy, hist[i]);
          if (w == 3) plate_force += fn;  // the plate's force (the walls are fixed)
        } else {
          hist[i] = 0.0;
        }
      };
      const std::vector<std::int32_t>& near = list_.wall_near[w];
      for (auto q = std::lower_bound(near.begin(), near.end(), static_cast<std::int32_t>(i0));
           q != near.end() && static_cast<std::size_t>(*q) < i1; ++q)
        contact(static_cast<std::size_t>(*q));
    };
    if (pl.sign > 0) on_particles(std::true_type{});
    else on_particles(std::false_type{});
  }
}

// ---------------------------------------------------------------------------------------------
// The loops for the features the scene uses. Frictionless: no tangential code in the force loop
// and no rotation in the kick (nothing exerts a torque, so nothing can spin up). Defined last, below
// every loop's template, so that every compiler instantiates the loops whose addresses it takes.
void Engine::select_force_loop() {
  const bool friction = params_.mu > 0 || params_.mu_wall > 0, three = p_.dimension == 3;
  forces_ = with_contact_law(params_.law, [friction, three](auto law) -> ForceLoop {
    using Law = decltype(law);
    if (three) return friction ? &Engine::forces_3d<Law, true> : &Engine::forces_3d<Law, false>;
    return friction ? &Engine::forces_2d<Law, true> : &Engine::forces_2d<Law, false>;
  });
  if (!friction)  // no stale torque from a frictional phase
    for (auto* t : {&p_.torque, &p_.torque_x, &p_.torque_y}) std::fill(t->begin(), t->end(), 0.0);
  const bool gravity = params_.gx != 0.0 || params_.gy != 0.0 || params_.gz != 0.0,
             local = params_.local_damping > 0.0;
  using Pick = void (Engine::*)();
  static constexpr Pick table[16] = {
      &Engine::pick_kicks<2, false, false, false>, &Engine::pick_kicks<2, false, false, true>,
      &Engine::pick_kicks<2, false, true, false>,  &Engine::pick_kicks<2, false, true, true>,
      &Engine::pick_kicks<2, true, false, false>,  &Engine::pick_kicks<2, true, false, true>,
      &Engine::pick_kicks<2, true, true, false>,   &Engine::pick_kicks<2, true, true, true>,
      &Engine::pick_kicks<3, false, false, false>, &Engine::pick_kicks<3, false, false, true>,
      &Engine::pick_kicks<3, false, true, false>,  &Engine::pick_kicks<3, false, true, true>,
      &Engine::pick_kicks<3, true, false, false>,  &Engine::pick_kicks<3, true, false, true>,
      &Engine::pick_kicks<3, true, true, false>,   &Engine::pick_kicks<3, true, true, true>};
  (this->*table[8 * int(three) + 4 * int(gravity) + 2 * int(local) + int(friction)])();
}

template <int Dim, bool Gravity, bool LocalDamping, bool Rotation>
void Engine::pick_kicks() {
  kick_drift_ = &Engine::kick_drift<Dim, Gravity, LocalDamping, Rotation>;
  kick_second_ = &Engine::kick<Dim, Gravity, LocalDamping, Rotation, false>;
}

}  // namespace swelldem::dem
