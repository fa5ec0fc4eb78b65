// engine_3d.hpp — the 3D cell's loops: the half kick, the drift and the force loop (each pair's
// kinematics handed to the law, each particle's sum, the cylinder, the floor and the plate).
// Included by engine.cpp only, whose statistics of a block are shared with the 2D layer: only
// what depends on the dimension is here, so the 2D loops carry nothing of it. Compiled under
// engine.cpp's floating-point options (no contraction into FMA), vectorised like the 2D loops
// (restrict pointers, branch-free pair loop).
//
// The force loop differs from the 2D layer's two passes. Per block of pairs it lists the touching
// pairs (about half of the listed ones in a packing), runs the law on them alone, contiguous, and
// adds each result to its two particles at once, in pair order: the order in which the 2D layer's
// second pass sums them, so nothing is stored per pair but its history. Threads own contiguous
// chunks of particles and compute the pairs (i, j) of their own i; a pair whose j another thread
// owns (a cross pair: a few per cent, at the shares' borders) is computed first, in a round of its
// own shared evenly among the threads, and its force on j added by j's owner before that owner's
// own pairs, where it comes in pair order. So every particle's sum is the same bits for any thread
// count. The kicks, the drift and the growth hook give each thread the particles it owns here
// (Engine::particle_range), so that their data stay in its core's caches. The walls (cylinder,
// floor, plate) go through the same three stages, body by body: the touching candidates listed,
// the law on them contiguous, then added to their particles.
//
// On a CPU with AVX-512 the listing of a thread's own pairs is written with intrinsics: each
// particle's x, y, z, r is one 32-byte load from a side-by-side copy (xyzr_, refreshed at each
// evaluation), eight pairs' are turned into vectors by shuffles in place of gathers of single
// values, and the touching pairs are packed to the front of each vector (compress). The same
// operations in the same order as the generic loops, so the same bits (a test runs the engine with
// each instruction set the CPU has and compares).
//
// Geometry (y vertical). Pair (i, j): n = (x_j - x_i) / |x_j - x_i|, overlap delta = r_i + r_j - d,
// lever arms a_i = r_i - delta/2, a_j = r_j - delta/2. The slip velocity of j's contact point
// relative to i's is u - (u.n) n with u = v_j - v_i - (a_i w_i + a_j w_j) x n. The force on i is
// -F_n n + F_t (on j its opposite), the torques a_i n x F_t on i and a_j n x F_t on j. A wall,
// the cylinder or the plate is a body j at rest (the plate moving along y) with a_j = 0 and
// a_i = r_i - delta; the cylinder's overlap is r_i - (R - rho_i), rho_i the centre's distance to
// the axis, its normal the horizontal radial direction outwards. The tangential history (a vector
// per contact, x y z) is turned onto the current tangent plane before each increment (contact.hpp).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <numeric>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace swelldem::dem {
namespace {

// The translational half kick of particles [0, n) of the given arrays (F + m g, Cundall damping
// per degree of freedom).
template <bool Gravity, bool LocalDamping, bool First>
SWELLDEM_INLINE inline void kick_translation_3d(
    std::size_t n, double* __restrict vx, double* __restrict vy, double* __restrict vz, const double* __restrict fx,
    const double* __restrict fy, const double* __restrict fz, [[maybe_unused]] const double* __restrict m,
    const double* __restrict im, [[maybe_unused]] double* __restrict dvx, [[maybe_unused]] double* __restrict dvy,
    [[maybe_unused]] double* __restrict dvz, [[maybe_unused]] Vec3 g, [[maybe_unused]] double alpha, double h) {
  for (std::size_t i = 0; i < n; ++i) {
    double Fx = fx[i], Fy = fy[i], Fz = fz[i];
    if constexpr (Gravity) {
      Fx += m[i] * g.x;
      Fy += m[i] * g.y;
      Fz += m[i] * g.z;
    }
    if constexpr (LocalDamping) {
      Fx -= alpha * std::abs(Fx) * sgn(vx[i]);
      Fy -= alpha * std::abs(Fy) * sgn(vy[i]);
      Fz -= alpha * std::abs(Fz) * sgn(vz[i]);
    }
    const double ax = Fx * im[i] * h, ay = Fy * im[i] * h, az = Fz * im[i] * h;
    vx[i] += ax;
    vy[i] += ay;
    vz[i] += az;
    if constexpr (First) {
      dvx[i] = ax;
      dvy[i] = ay;
      dvz[i] = az;
    }
  }
}

// The rotational half kick: the spin about each axis from its torque (a sphere: I isotropic).
template <bool LocalDamping>
SWELLDEM_INLINE inline void kick_rotation_3d(std::size_t n, double* __restrict wx, double* __restrict wy,
                                             double* __restrict wz, const double* __restrict tx,
                                             const double* __restrict ty, const double* __restrict tz,
                                             const double* __restrict iI, [[maybe_unused]] double alpha, double h) {
  for (std::size_t i = 0; i < n; ++i) {
    double Tx = tx[i], Ty = ty[i], Tz = tz[i];
    if constexpr (LocalDamping) {
      Tx -= alpha * std::abs(Tx) * sgn(wx[i]);
      Ty -= alpha * std::abs(Ty) * sgn(wy[i]);
      Tz -= alpha * std::abs(Tz) * sgn(wz[i]);
    }
    wx[i] += Tx * iI[i] * h;
    wy[i] += Ty * iI[i] * h;
    wz[i] += Tz * iI[i] * h;
  }
}

template <bool Gravity, bool LocalDamping, bool Rotation, bool First>
SWELLDEM_INLINE inline void kick_particles_3d(std::size_t i0, std::size_t i1, Particles& p, std::vector<double>& dvx,
                                              std::vector<double>& dvy, std::vector<double>& dvz, Vec3 g, double alpha,
                                              double h) {
  kick_translation_3d<Gravity, LocalDamping, First>(
      i1 - i0, p.vx.data() + i0, p.vy.data() + i0, p.vz.data() + i0, p.fx.data() + i0, p.fy.data() + i0,
      p.fz.data() + i0, p.m.data() + i0, p.inv_m.data() + i0, dvx.data() + i0, dvy.data() + i0, dvz.data() + i0, g,
      alpha, h);
  if constexpr (Rotation)
    kick_rotation_3d<LocalDamping>(i1 - i0, p.omega_x.data() + i0, p.omega_y.data() + i0, p.omega.data() + i0,
                                   p.torque_x.data() + i0, p.torque_y.data() + i0, p.torque.data() + i0,
                                   p.inv_I.data() + i0, alpha, h);
}

// The 3D drift of particles [0, n); true when one moved `reach` or more since the list's build.
SWELLDEM_INLINE inline bool drift_particles_3d(std::size_t n, double* __restrict x, double* __restrict y,
                                               double* __restrict z, const double* __restrict vx,
                                               const double* __restrict vy, const double* __restrict vz,
                                               const double* __restrict xb, const double* __restrict yb,
                                               const double* __restrict zb, double reach, double h) {
  const double reach2 = reach * reach;
  std::size_t far = 0;  // a count, not a flag: an integer sum vectorises, an or of bools does not
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += vx[i] * h;
    y[i] += vy[i] * h;
    z[i] += vz[i] * h;
    const double dx = x[i] - xb[i], dy = y[i] - yb[i], dz = z[i] - zb[i];
    far += !(dx * dx + dy * dy + dz * dz < reach2);
  }
  return far > 0;
}

// The force and torque sums of particles [i0, i1) set to zero, for the force loop to add to.
template <bool Torques>
SWELLDEM_INLINE inline void zero_sums_3d(std::size_t i0, std::size_t i1, Particles& p) {
  for (std::vector<double>* sum : {&p.fx, &p.fy, &p.fz}) std::fill(sum->data() + i0, sum->data() + i1, 0.0);
  if constexpr (Torques)
    for (std::vector<double>* sum : {&p.torque_x, &p.torque_y, &p.torque})
      std::fill(sum->data() + i0, sum->data() + i1, 0.0);
}

// The arrays the 3D force loop reads and writes (an Engine's). Each touching pair adds its force
// and torques to its particles' sums at once (in pair order: the order of every particle's sum).
struct PairArrays3 {
  const std::int32_t *pi, *pj;
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *r, *k, *im;
  const double *dvx, *dvy, *dvz;  // v(t+dt) - v(t+dt/2), predicted
  const double* xyzr;             // x, y, z, r of particle i at 4 i (a copy, 32-byte aligned)
  double* ft;                     // tangential history, three values per pair, updated
  double *fx, *fy, *fz, *tx, *ty, *tz;  // the particles' sums
};

PairArrays3 pair_arrays_3d(NeighbourList& list, Particles& p, const std::vector<double>& dvx,
                           const std::vector<double>& dvy, const std::vector<double>& dvz, const double* xyzr) {
  return {list.pi.data(), list.pj.data(), p.x.data(),       p.y.data(),       p.z.data(),     p.vx.data(),
          p.vy.data(),    p.vz.data(),    p.omega_x.data(), p.omega_y.data(), p.omega.data(), p.r.data(),
          p.k.data(),     p.inv_m.data(), dvx.data(),       dvy.data(),       dvz.data(),     xyzr,
          list.ft.data(),
          p.fx.data(),    p.fy.data(),    p.fz.data(),      p.torque_x.data(), p.torque_y.data(), p.torque.data()};
}

inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// The tangential part u - (u.n) n of a relative velocity u.
inline Vec3 tangential_part(const Vec3& u, const Vec3& n) {
  const double un = u.x * n.x + u.y * n.y + u.z * n.z;
  return {u.x - un * n.x, u.y - un * n.y, u.z - un * n.z};
}

// The length of a block's scratch arrays in 3D: a block's and 64 bytes more, so that the k-th
// values of arrays side by side are not 4 KiB apart. They would all fall in one set of the
// first-level cache, which holds only a few lines of a set, while a stage reads and writes up to
// twenty-five of them (5 % of a 1 000-grain step, measured). The 2D layer's five are not padded
// (no gain there).
inline constexpr std::size_t kPairScratch = kPairBlock + 8, kWallScratch = kParticleBlock + 8;

// The touching pairs k of a block, contiguous in k (so that the second stage vectorises): the
// first stage's separations, and what the second stage writes: what the third stage puts in the
// pair's record, and what the block's statistics sum.
struct TouchingOut3 {
  double dx[kPairScratch], dy[kPairScratch], dz[kPairScratch];     // x_j - x_i, from the first stage
  double ri[kPairScratch], rj[kPairScratch];                       // the radii of pi and pj, from the first stage
  double fx[kPairScratch], fy[kPairScratch], fz[kPairScratch];     // the force on pi
  double hx[kPairScratch], hy[kPairScratch], hz[kPairScratch];     // the tangential history, read and updated
  double tix[kPairScratch], tiy[kPairScratch], tiz[kPairScratch];  // the torque on pi
  double tjx[kPairScratch], tjy[kPairScratch], tjz[kPairScratch];  // the torque on pj
  double fn[kPairScratch], delta[kPairScratch], kn[kPairScratch], half_rs[kPairScratch], ratio[kPairScratch];
};

// The listed pairs of a block in list order, for the first stage: each one's separation and
// whether it touches.
struct ListedPairs3 {
  double dx[kPairScratch], dy[kPairScratch], dz[kPairScratch];
  std::int32_t touches[kPairScratch];
  std::int32_t place[kPairScratch];  // the touching ones' places in the block, in order
};

// The first stage's first loop: the separation of every listed pair pair_at(0 .. count) and
// whether it touches, x_j - x_i and (r_i + r_j)^2 > |x_j - x_i|^2.
template <class PairAt>
SWELLDEM_INLINE inline void listed_separations_3d(std::size_t count, const PairAt& pair_at, const PairArrays3 a,
                                                  ListedPairs3& __restrict l) {
  SWELLDEM_NO_PAIR_OVERLAP
  for (std::size_t q = 0; q < count; ++q) {
    const std::size_t c = pair_at(q);
    const std::int32_t i = a.pi[c], j = a.pj[c];
    const double dx = a.x[j] - a.x[i], dy = a.y[j] - a.y[i], dz = a.z[j] - a.z[i];
    const double rs = a.r[i] + a.r[j];
    l.dx[q] = dx;
    l.dy[q] = dy;
    l.dz[q] = dz;
    l.touches[q] = dx * dx + dy * dy + dz * dz < rs * rs;
  }
}

// Whether a thread's own pairs are listed by rows (touching_pairs_avx512): then, and only then,
// each evaluation copies the particles' x, y, z, r side by side.
inline bool listing_by_rows() {
#if defined(__x86_64__)
  return widest_simd() == Simd::avx512;
#else
  return false;
#endif
}

// A block's pairs c0, c0 + 1, ... of the list (a thread's own pairs), as the first stage reads them.
struct ListRange {
  std::size_t c0;
  std::size_t operator()(std::size_t k) const { return c0 + k; }
};

#if defined(__x86_64__)
#define SWELLDEM_AVX512 __attribute__((target("avx512f")))
// GCC 12 warns of the undefined vector its own intrinsics start from (its bug 105593, fixed in 13);
// clang has no such warning (and would warn of the unknown name).
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// Two particles' x, y, z, r in the low and high halves of one vector.
SWELLDEM_AVX512 SWELLDEM_INLINE inline __m512d two_rows_avx512(const double* xyzr, std::int32_t k0, std::int32_t k1) {
  const __m256d lo = _mm256_load_pd(xyzr + 4 * static_cast<std::size_t>(k0));
  const __m256d hi = _mm256_load_pd(xyzr + 4 * static_cast<std::size_t>(k1));
  return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}
// x, y, z, r of the particles at[0 .. 8) as four vectors, lane k for at[k].
SWELLDEM_AVX512 SWELLDEM_INLINE inline void columns_avx512(const double* xyzr, const std::int32_t* at, __m512d& x,
                                                           __m512d& y, __m512d& z, __m512d& r) {
  const __m512d z0 = two_rows_avx512(xyzr, at[0], at[2]), z1 = two_rows_avx512(xyzr, at[1], at[3]);
  const __m512d z2 = two_rows_avx512(xyzr, at[4], at[6]), z3 = two_rows_avx512(xyzr, at[5], at[7]);
  const __m512d t0 = _mm512_unpacklo_pd(z0, z1), t1 = _mm512_unpackhi_pd(z0, z1);  // x0 x1 z0 z1 | x2 x3 z2 z3
  const __m512d t2 = _mm512_unpacklo_pd(z2, z3), t3 = _mm512_unpackhi_pd(z2, z3);  // and y, r likewise
  x = _mm512_shuffle_f64x2(t0, t2, 0x88);
  z = _mm512_shuffle_f64x2(t0, t2, 0xDD);
  y = _mm512_shuffle_f64x2(t1, t3, 0x88);
  r = _mm512_shuffle_f64x2(t1, t3, 0xDD);
}

// The first stage for the pairs c0 .. c0 + count of the list, eight at a time with AVX-512: each
// particle's x, y, z, r is one 32-byte load from the side-by-side copy, and eight of them are
// turned into four vectors (x, y, z, r of eight pairs) by shuffles, in place of sixteen gathers
// of single values; the touching ones are then packed to the front of each vector (compress) and
// stored at the end of the list so far. The same operations in the same order as the generic
// stage (touching_pairs_3d below), so the same bits and the same list.
SWELLDEM_AVX512 __attribute__((noinline)) std::size_t touching_pairs_avx512(
    std::size_t c0, std::size_t count, const PairArrays3 a, std::int32_t* __restrict touching,
    std::int32_t* __restrict ti, std::int32_t* __restrict tj, TouchingOut3& __restrict o) {
  std::size_t m = 0, q = 0;
  const __m512i lane = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  // The eight int32 at `from` packed by `keep` and stored at `to` (eight written, popcount kept).
  auto pack = [](__mmask16 keep, __m512i v, std::int32_t* to) SWELLDEM_AVX512 SWELLDEM_INLINE {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(to), _mm512_castsi512_si256(_mm512_maskz_compress_epi32(keep, v)));
  };
  for (; q + 8 <= count; q += 8) {
    __m512d xi, yi, zi, ri, xj, yj, zj, rj;
    const std::int32_t *at_i = a.pi + c0 + q, *at_j = a.pj + c0 + q;
    columns_avx512(a.xyzr, at_i, xi, yi, zi, ri);
    columns_avx512(a.xyzr, at_j, xj, yj, zj, rj);
    const __m512d dx = _mm512_sub_pd(xj, xi), dy = _mm512_sub_pd(yj, yi), dz = _mm512_sub_pd(zj, zi);
    const __m512d rs = _mm512_add_pd(ri, rj);
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __mmask8 touches = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ);
    _mm512_storeu_pd(o.dx + m, _mm512_maskz_compress_pd(touches, dx));
    _mm512_storeu_pd(o.dy + m, _mm512_maskz_compress_pd(touches, dy));
    _mm512_storeu_pd(o.dz + m, _mm512_maskz_compress_pd(touches, dz));
    _mm512_storeu_pd(o.ri + m, _mm512_maskz_compress_pd(touches, ri));
    _mm512_storeu_pd(o.rj + m, _mm512_maskz_compress_pd(touches, rj));
    const auto c = static_cast<std::int32_t>(c0 + q);
    pack(touches, _mm512_add_epi32(lane, _mm512_set1_epi32(c)), touching + m);
    pack(touches, _mm512_castsi256_si512(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(at_i))), ti + m);
    pack(touches, _mm512_castsi256_si512(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(at_j))), tj + m);
    m += static_cast<std::size_t>(__builtin_popcount(touches));
  }
  for (; q < count; ++q) {  // the last few
    const std::size_t c = c0 + q;
    const std::int32_t i = a.pi[c], j = a.pj[c];
    const double dx = a.x[j] - a.x[i], dy = a.y[j] - a.y[i], dz = a.z[j] - a.z[i];
    const double rs = a.r[i] + a.r[j];
    if (dx * dx + dy * dy + dz * dz < rs * rs) {
      touching[m] = static_cast<std::int32_t>(c);
      ti[m] = i;
      tj[m] = j;
      o.dx[m] = dx;
      o.dy[m] = dy;
      o.dz[m] = dz;
      o.ri[m] = a.r[i];
      o.rj[m] = a.r[j];
      ++m;
    }
  }
  return m;
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#undef SWELLDEM_AVX512
#endif

// First stage: the touching pairs among pairs pair_at(0 .. count) (at most kPairBlock), listed in
// that order (pair, i, j and their separation) for the second stage. In three loops without a
// branch (about half of the listed pairs touch, at random: a branch would be mispredicted half the
// time): every listed pair's separation and contact (vectorised gathers), the touching ones'
// places (a running count: the only serial loop, one load and one store per pair), and their
// data gathered in order. Returns their count.
template <class PairAt>
SWELLDEM_INLINE inline std::size_t touching_pairs_3d(std::size_t count, const PairAt& pair_at, const PairArrays3 a,
                                                     std::int32_t* __restrict touching, std::int32_t* __restrict ti,
                                                     std::int32_t* __restrict tj, TouchingOut3& __restrict o) {
  thread_local ListedPairs3 l;
  listed_separations_3d(count, pair_at, a, l);
  std::size_t m = 0;
  for (std::size_t q = 0; q < count; ++q) {
    l.place[m] = static_cast<std::int32_t>(q);
    m += static_cast<std::size_t>(l.touches[q]);
  }
  SWELLDEM_NO_PAIR_OVERLAP
  for (std::size_t k = 0; k < m; ++k) {
    const auto q = static_cast<std::size_t>(l.place[k]);
    const std::size_t c = pair_at(q);
    touching[k] = static_cast<std::int32_t>(c);
    ti[k] = a.pi[c];
    tj[k] = a.pj[c];
    o.dx[k] = l.dx[q];
    o.dy[k] = l.dy[q];
    o.dz[k] = l.dz[q];
    o.ri[k] = a.r[a.pi[c]];
    o.rj[k] = a.r[a.pj[c]];
  }
  return m;
}
SWELLDEM_INLINE inline std::size_t touching_pairs_3d(std::size_t count, const ListRange& range, const PairArrays3 a,
                                                     std::int32_t* __restrict touching, std::int32_t* __restrict ti,
                                                     std::int32_t* __restrict tj, TouchingOut3& __restrict o) {
#if defined(__x86_64__)
  if (listing_by_rows()) return touching_pairs_avx512(range.c0, count, a, touching, ti, tj, o);
#endif
  return touching_pairs_3d<ListRange>(count, range, a, touching, ti, tj, o);
}

// The tangential histories (x, y, z at 3 c) of the m contacts at[0 .. m), gathered into the
// second stage's input (a pair's or a wall contact's).
SWELLDEM_INLINE inline void gather_histories_3d(const std::int32_t* __restrict at, std::size_t m,
                                                const double* __restrict hist, double* __restrict hx,
                                                double* __restrict hy, double* __restrict hz) {
  for (std::size_t k = 0; k < m; ++k) {
    const double* h = hist + 3 * static_cast<std::size_t>(at[k]);
    hx[k] = h[0];
    hy[k] = h[1];
    hz[k] = h[2];
  }
}

// Second stage: each touching pair's kinematics handed to the law (the pair loop of
// the 2D layer, with the history a vector turned with the contact frame), pairs (ti, tj)[0, m).
// Branch-free and contiguous in k, so it vectorises (gathers of the particles' data only).
template <class Law, bool Friction>
SWELLDEM_INLINE inline void touching_forces_3d(const std::int32_t* __restrict ti, const std::int32_t* __restrict tj,
                                               std::size_t m, const PairArrays3 a, const ContactCoefficients q,
                                               TouchingOut3& __restrict o) {
  SWELLDEM_NO_PAIR_OVERLAP
  for (std::size_t k = 0; k < m; ++k) {
    const std::int32_t i = ti[k], j = tj[k];
    const double dx = o.dx[k], dy = o.dy[k], dz = o.dz[k];
    const double d2 = dx * dx + dy * dy + dz * dz, rs = o.ri[k] + o.rj[k];
    const double sk = a.k[i] + a.k[j], sim = a.im[i] + a.im[j];  // one division, as in 2D
    const double s = 1.0 / (sk * rs * sim);
    const double kc = 2.0 * a.k[i] * a.k[j] * (rs * sim) * s;
    const double rstar = o.ri[k] * o.rj[k] * (sk * sim) * s;
    const double mstar = sk * rs * s;
    const double d = std::sqrt(d2), inv_d = 1.0 / d;
    const Vec3 n{dx * inv_d, dy * inv_d, dz * inv_d};
    const double delta = rs - d;
    const double vn = (a.vx[j] - a.vx[i] + a.dvx[j] - a.dvx[i]) * n.x + (a.vy[j] - a.vy[i] + a.dvy[j] - a.dvy[i]) * n.y +
                      (a.vz[j] - a.vz[i] + a.dvz[j] - a.dvz[i]) * n.z;
    const double ai = o.ri[k] - 0.5 * delta, aj = o.rj[k] - 0.5 * delta;
    Vec3 vt{0.0, 0.0, 0.0}, h{0.0, 0.0, 0.0};
    if constexpr (Friction) {
      const Vec3 W{ai * a.wx[i] + aj * a.wx[j], ai * a.wy[i] + aj * a.wy[j], ai * a.wz[i] + aj * a.wz[j]};
      const Vec3 Wn = cross(W, n);
      vt = tangential_part({a.vx[j] - a.vx[i] - Wn.x, a.vy[j] - a.vy[i] - Wn.y, a.vz[j] - a.vz[i] - Wn.z}, n);
      h = rotated_onto_plane({o.hx[k], o.hy[k], o.hz[k]}, n);
    }
    const ContactForce3 f = Law::template interact<Friction>(ContactKinematics3{true, kc, rstar, mstar, delta, vn, vt}, q, h);
    double fxi = -f.normal * n.x, fyi = -f.normal * n.y, fzi = -f.normal * n.z;
    if constexpr (Friction) {
      const Vec3& F = f.tangential;
      fxi += F.x;
      fyi += F.y;
      fzi += F.z;
      o.hx[k] = F.x;
      o.hy[k] = F.y;
      o.hz[k] = F.z;
      const Vec3 nF = cross(n, F);
      o.tix[k] = ai * nF.x;
      o.tiy[k] = ai * nF.y;
      o.tiz[k] = ai * nF.z;
      o.tjx[k] = aj * nF.x;
      o.tjy[k] = aj * nF.y;
      o.tjz[k] = aj * nF.z;
    }
    o.fx[k] = fxi;
    o.fy[k] = fyi;
    o.fz[k] = fzi;
    o.fn[k] = f.normal;
    o.delta[k] = delta;
    o.kn[k] = f.stiffness;
    o.half_rs[k] = 0.5 * rs;
    o.ratio[k] = delta / std::min(o.ri[k], o.rj[k]);
  }
}

// The touching pairs' statistics, as pair_statistics reads them: the compact outputs, k for the pair.
struct TouchingStats3 {
  const double *fn, *delta, *kn, *half_rs, *ratio;
  const std::int32_t *pi, *pj;
  const double* r;
};

// Third stage: each touching pair's force and torques added to its particles' sums, the force on
// pj as x + (-f) = x - f; pj only when below `owned_end` (a later one is another thread's, which
// adds it from its cross records). With friction, the updated histories put back.
template <bool Friction>
SWELLDEM_INLINE inline void add_to_particles_3d(const std::int32_t* __restrict touching, const std::int32_t* __restrict ti,
                                                const std::int32_t* __restrict tj, std::size_t m, const PairArrays3 a,
                                                const TouchingOut3& __restrict o, std::size_t owned_end) {
  for (std::size_t k = 0; k < m; ++k) {
    const auto i = static_cast<std::size_t>(ti[k]), j = static_cast<std::size_t>(tj[k]);
    a.fx[i] += o.fx[k];
    a.fy[i] += o.fy[k];
    a.fz[i] += o.fz[k];
    if constexpr (Friction) {
      a.tx[i] += o.tix[k];
      a.ty[i] += o.tiy[k];
      a.tz[i] += o.tiz[k];
    }
    if (j < owned_end) {
      a.fx[j] -= o.fx[k];
      a.fy[j] -= o.fy[k];
      a.fz[j] -= o.fz[k];
      if constexpr (Friction) {
        a.tx[j] += o.tjx[k];
        a.ty[j] += o.tjy[k];
        a.tz[j] += o.tjz[k];
      }
    }
    if constexpr (Friction) {
      double* h = a.ft + 3 * static_cast<std::size_t>(touching[k]);
      h[0] = o.hx[k];
      h[1] = o.hy[k];
      h[2] = o.hz[k];
    }
  }
}

// The pairs [c0, c1) (at most kPairBlock): the touching pairs listed, their histories gathered,
// every history of the block cleared (what a pair not touching keeps), their forces computed and
// added to their particles. Returns the block's statistics, summed over its touching pairs in pair
// order (the pairs not touching add nothing).
template <class Law, bool Friction>
SWELLDEM_INLINE inline ContactStats pair_forces_3d(std::size_t c0, std::size_t c1, const PairArrays3 a,
                                                   const ContactCoefficients q, std::size_t owned_end) {
  std::int32_t touching[kPairScratch], ti[kPairScratch], tj[kPairScratch];
  thread_local TouchingOut3 o;
  const std::size_t m = touching_pairs_3d(c1 - c0, ListRange{c0}, a, touching, ti, tj, o);
  if constexpr (Friction) {
    gather_histories_3d(touching, m, a.ft, o.hx, o.hy, o.hz);
    std::fill(a.ft + 3 * c0, a.ft + 3 * c1, 0.0);
  }
  touching_forces_3d<Law, Friction>(ti, tj, m, a, q, o);
  add_to_particles_3d<Friction>(touching, ti, tj, m, a, o, owned_end);
  return pair_statistics(0, m, TouchingStats3{o.fn, o.delta, o.kn, o.half_rs, o.ratio, ti, tj, a.r});
}

// Cross pairs (pj owned by a later thread than pi) cross[0 .. size), in pair order: the touching
// ones' force and torque on pj, for pj's owner to add before its own pairs. Reads the histories
// only (the owner of pi computes the same pair again and keeps its history).
template <class Law, bool Friction>
SWELLDEM_INLINE inline void cross_pair_forces_3d(const std::int32_t* cross, std::size_t size, const PairArrays3 a,
                                                 const ContactCoefficients q, std::vector<CrossPairForce>& out) {
  std::int32_t touching[kPairScratch], ti[kPairScratch], tj[kPairScratch];
  thread_local TouchingOut3 o;
  out.clear();
  for (std::size_t b0 = 0; b0 < size; b0 += kPairBlock) {
    const std::int32_t* at = cross + b0;
    const std::size_t count = std::min(kPairBlock, size - b0);
    auto pair_at = [at](std::size_t k) { return static_cast<std::size_t>(at[k]); };
    const std::size_t m = touching_pairs_3d(count, pair_at, a, touching, ti, tj, o);
    if constexpr (Friction) gather_histories_3d(touching, m, a.ft, o.hx, o.hy, o.hz);
    touching_forces_3d<Law, Friction>(ti, tj, m, a, q, o);
    for (std::size_t k = 0; k < m; ++k) {
      CrossPairForce f{static_cast<std::size_t>(tj[k]), {-o.fx[k], -o.fy[k], -o.fz[k]}, {0.0, 0.0, 0.0}};
      if constexpr (Friction) f.torque = {o.tjx[k], o.tjy[k], o.tjz[k]};
      out.push_back(f);
    }
  }
}

// The particles' arrays a wall contact reads (an Engine's), and the walls' stiffness.
struct WallArrays3 {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *r, *k, *m;
  const double *dvx, *dvy, *dvz;  // v(t+dt) - v(t+dt/2), predicted
  double *fx, *fy, *fz, *tx, *ty, *tz;  // the particles' sums
  double wall_k;                        // N/m^2; 0: a wall as stiff as its particle
};

WallArrays3 wall_arrays_3d(Particles& p, const std::vector<double>& dvx, const std::vector<double>& dvy,
                           const std::vector<double>& dvz, double wall_k) {
  return {p.x.data(),  p.y.data(),  p.z.data(),  p.vx.data(), p.vy.data(), p.vz.data(),
          p.omega_x.data(), p.omega_y.data(), p.omega.data(), p.r.data(), p.k.data(), p.m.data(),
          dvx.data(), dvy.data(), dvz.data(), p.fx.data(), p.fy.data(), p.fz.data(),
          p.torque_x.data(), p.torque_y.data(), p.torque.data(), wall_k};
}

// A wall body's motion: its vertical velocity and that velocity's predicted change (the plate's).
struct WallBody3 {
  double vy, dvy;
};

// The contacts of one body with a block's particles, contiguous in k: the first stage's particle,
// overlap and normal, then what the law gives.
struct WallContacts3 {
  std::int32_t i[kWallScratch];
  double delta[kWallScratch], nx[kWallScratch], ny[kWallScratch], nz[kWallScratch];
  double hx[kWallScratch], hy[kWallScratch], hz[kWallScratch];  // the history, read and updated
  double fx[kWallScratch], fy[kWallScratch], fz[kWallScratch];  // the force on the particle
  double tx[kWallScratch], ty[kWallScratch], tz[kWallScratch];  // its torque
  double fn[kWallScratch], kn[kWallScratch];
};

// The candidates of a body in list order, for the first stage: each one's overlap, normal and
// whether it touches.
struct WallListed3 {
  double delta[kWallScratch], nx[kWallScratch], nz[kWallScratch];
  std::int32_t touches[kWallScratch];
  std::int32_t place[kWallScratch];  // the touching ones' places among the candidates, in order
};

// The touching ones among the listed candidates at(0 .. count), in order (the pairs' running count).
template <class At>
SWELLDEM_INLINE inline std::size_t list_wall_contacts_3d(std::size_t count, const At& at, WallListed3& __restrict l,
                                                         double ny, WallContacts3& __restrict o) {
  std::size_t m = 0;
  for (std::size_t c = 0; c < count; ++c) {
    l.place[m] = static_cast<std::int32_t>(c);
    m += static_cast<std::size_t>(l.touches[c]);
  }
  for (std::size_t k = 0; k < m; ++k) {
    const auto c = static_cast<std::size_t>(l.place[k]);
    o.i[k] = static_cast<std::int32_t>(at(c));
    o.delta[k] = l.delta[c];
    o.nx[k] = l.nx[c];
    o.ny[k] = ny;
    o.nz[k] = l.nz[c];
  }
  return m;
}

// First stage, the cylinder of radius R about x = z = R: overlap r - (R - rho), rho the centre's
// distance to the axis, normal (x - R, 0, z - R) / rho.
template <class At>
SWELLDEM_INLINE inline std::size_t touching_cylinder_3d(std::size_t count, const At& at, const WallArrays3& a,
                                                        double R, WallContacts3& __restrict o) {
  thread_local WallListed3 l;
  SWELLDEM_NO_PAIR_OVERLAP
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t i = at(c);
    const double ex = a.x[i] - R, ez = a.z[i] - R, rho = std::sqrt(ex * ex + ez * ez);
    const double delta = a.r[i] - (R - rho);
    l.delta[c] = delta;
    l.nx[c] = ex / rho;
    l.nz[c] = ez / rho;
    l.touches[c] = delta > 0.0;
  }
  return list_wall_contacts_3d(count, at, l, 0.0, o);
}

// First stage, a plane: overlap r - (offset - sign c), c the coordinate along its axis.
template <class At>
SWELLDEM_INLINE inline std::size_t touching_plane_3d(std::size_t count, const At& at, const WallArrays3& a,
                                                     const Plane& pl, WallContacts3& __restrict o) {
  thread_local WallListed3 l;
  const double* coordinate = pl.axis == 0 ? a.x : a.y;
  const double offset = pl.offset, sign = pl.sign, nx = pl.nx();
  SWELLDEM_NO_PAIR_OVERLAP
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t i = at(c);
    const double delta = a.r[i] - (offset - sign * coordinate[i]);
    l.delta[c] = delta;
    l.nx[c] = nx;
    l.nz[c] = 0.0;
    l.touches[c] = delta > 0.0;
  }
  return list_wall_contacts_3d(count, at, l, pl.ny(), o);
}

SWELLDEM_INLINE inline void drop_history(double* hist, std::size_t i) { hist[3 * i] = hist[3 * i + 1] = hist[3 * i + 2] = 0.0; }

// Second stage: each listed contact's kinematics handed to the law (the wall a body j at rest but
// for its vertical motion, lever arm a = r - delta), contiguous in k and branch-free.
template <class Law, bool Friction>
SWELLDEM_INLINE inline void wall_contact_forces_3d(std::size_t m, const WallArrays3 a, const WallBody3 b,
                                                   const ContactCoefficients q, WallContacts3& __restrict o) {
  const double wall_k = a.wall_k;
  SWELLDEM_NO_PAIR_OVERLAP
  for (std::size_t k = 0; k < m; ++k) {
    const auto i = static_cast<std::size_t>(o.i[k]);
    const double delta = o.delta[k];
    const Vec3 n{o.nx[k], o.ny[k], o.nz[k]};
    const double kc = wall_k > 0 ? contact_stiffness(a.k[i], wall_k) : a.k[i];
    const Vec3 dv{-a.vx[i], b.vy - a.vy[i], -a.vz[i]};
    const double vn = (dv.x - a.dvx[i]) * n.x + (dv.y + b.dvy - a.dvy[i]) * n.y + (dv.z - a.dvz[i]) * n.z;
    const double arm = a.r[i] - delta;  // lever arm to the wall
    Vec3 vt{0.0, 0.0, 0.0}, h{0.0, 0.0, 0.0};
    if constexpr (Friction) {
      const Vec3 wn = cross({a.wx[i], a.wy[i], a.wz[i]}, n);
      vt = tangential_part({dv.x - arm * wn.x, dv.y - arm * wn.y, dv.z - arm * wn.z}, n);
      h = rotated_onto_plane({o.hx[k], o.hy[k], o.hz[k]}, n);
    }
    const ContactForce3 f = Law::template interact<Friction>(ContactKinematics3{true, kc, a.r[i], a.m[i], delta, vn, vt}, q, h);
    o.fx[k] = -f.normal * n.x + f.tangential.x;
    o.fy[k] = -f.normal * n.y + f.tangential.y;
    o.fz[k] = -f.normal * n.z + f.tangential.z;
    if constexpr (Friction) {
      o.hx[k] = f.tangential.x;
      o.hy[k] = f.tangential.y;
      o.hz[k] = f.tangential.z;
      const Vec3 nF = cross(n, f.tangential);
      o.tx[k] = arm * nF.x;
      o.ty[k] = arm * nF.y;
      o.tz[k] = arm * nF.z;
    }
    o.fn[k] = f.normal;
    o.kn[k] = f.stiffness;
  }
}

// Third stage: each contact added to its particle's sums and histories and to the statistics, in
// particle order. Returns the sum of the normal forces (the plate's force when the body is it).
template <bool Friction>
SWELLDEM_INLINE inline double add_wall_contacts_3d(std::size_t m, const WallArrays3 a, double* hist,
                                                   const WallContacts3& o, ContactStats& s) {
  double sum_fn = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    const auto i = static_cast<std::size_t>(o.i[k]);
    a.fx[i] += o.fx[k];
    a.fy[i] += o.fy[k];
    a.fz[i] += o.fz[k];
    if constexpr (Friction) {
      hist[3 * i] = o.hx[k];
      hist[3 * i + 1] = o.hy[k];
      hist[3 * i + 2] = o.hz[k];
      a.tx[i] += o.tx[k];
      a.ty[i] += o.ty[k];
      a.tz[i] += o.tz[k];
    }
    add_wall_contact(s, i, a.r[i], o.delta[k], o.fn[k], o.kn[k]);
    sum_fn += o.fn[k];
  }
  return sum_fn;
}

}  // namespace

// The 3D force loop's split among T threads: thread t owns the particles of chunks
// [force_chunks_[t], force_chunks_[t+1]) and computes its pairs (i, j) (i its own); its cross
// pairs are those whose j is a later thread's. A chunk's work is counted from its listed pairs,
// its particles and, from the last evaluation, its touching pairs and wall contacts (the lower
// chunks of a column hold more of both); the shares follow each thread's measured speed on its
// last share (cores differ), each border at the chunk border nearest its share. Made again after
// a list build, a change of T, kResplitEvaluations evaluations, and once after the first
// evaluation (the first split knows no contacts yet, and its times measure that wrong split, so the
// second ignores them). Which thread computes what changes no bit.
void Engine::split_force_loop_3d() {
  constexpr long kResplitEvaluations = 200;
  const int T = team_.size();
  const auto T_ = static_cast<std::size_t>(T);
  const bool contacts_known = !chunk_contacts_.empty();  // from the first evaluation on
  if (force_split_key_ == std::pair{list_.builds, T} && split_evaluations_ < kResplitEvaluations &&
      (split_weighed_contacts_ || !contacts_known))
    return;
  std::vector<double> speed(T_, 1.0);  // work per second of each thread on its last share
  if (thread_seconds_.size() == T_ && split_evaluations_ > 0 && split_weighed_contacts_) {
    for (std::size_t t = 0; t < T_; ++t)
      if (thread_seconds_[t] > 0.0 && thread_work_[t] > 0.0) speed[t] = thread_work_[t] / thread_seconds_[t];
    const double mean = std::accumulate(speed.begin(), speed.end(), 0.0) / static_cast<double>(T);
    for (double& v : speed) v = std::clamp(v / mean, 0.5, 2.0);
  }
  force_split_key_ = {list_.builds, T};
  split_evaluations_ = 0;
  split_weighed_contacts_ = contacts_known;
  const std::size_t n = p_.size(), chunks = blocks_of(n, list_.chunk);
  std::vector<double> before(chunks + 1, 0.0);  // the work of chunks [0, k)
  for (std::size_t k = 0; k < chunks; ++k) {
    const double listed = static_cast<double>(list_.chunk_pairs[k + 1] - list_.chunk_pairs[k]);
    const double particles = static_cast<double>(std::min(n, (k + 1) * list_.chunk) - k * list_.chunk);
    const double contacts = k < chunk_contacts_.size() ? chunk_contacts_[k] : 0.0;
    before[k + 1] = before[k] + listed + 2.0 * particles + 3.0 * contacts;
  }
  const double all_speed = std::accumulate(speed.begin(), speed.end(), 0.0);
  force_chunks_.assign(T_ + 1, chunks);
  force_chunks_[0] = 0;
  double share = 0.0;
  std::size_t k = 0;
  for (std::size_t t = 1; t < T_; ++t) {
    share += speed[t - 1] / all_speed;
    const double target = share * before[chunks];
    while (k < chunks && before[k] < target) ++k;
    if (k > force_chunks_[t - 1] + 1 && target - before[k - 1] < before[k] - target) --k;  // the nearer chunk border
    force_chunks_[t] = k;
  }
  thread_work_.assign(T_, 0.0);
  thread_seconds_.assign(T_, 0.0);
  for (std::size_t t = 0; t < T_; ++t) thread_work_[t] = before[force_chunks_[t + 1]] - before[force_chunks_[t]];
  cross_pairs_.clear();
  cross_forces_.resize(T_);
  for (std::size_t t = 0; t + 1 < T_; ++t) {
    const std::size_t end = std::min(n, force_chunks_[t + 1] * list_.chunk);
    for (std::size_t c = list_.chunk_pairs[force_chunks_[t]]; c < list_.chunk_pairs[force_chunks_[t + 1]]; ++c)
      if (static_cast<std::size_t>(list_.pj[c]) >= end) cross_pairs_.push_back(static_cast<std::int32_t>(c));
  }
}

// x, y, z, r of particles [i0, i1) side by side in `rows` (4 i), for the listing's loads by rows.
// Each thread copies its own particles in the first round of an evaluation: the cross pairs' round
// with T > 1 (whose listing is the generic one, which reads no row), else the only round. Nothing
// to copy when the pairs are not listed by rows.
inline void copy_rows_3d(const Particles& p, std::size_t i0, std::size_t i1, double* __restrict rows) {
  if (!listing_by_rows()) return;
  for (std::size_t i = i0; i < i1; ++i) {
    rows[4 * i] = p.x[i];
    rows[4 * i + 1] = p.y[i];
    rows[4 * i + 2] = p.z[i];
    rows[4 * i + 3] = p.r[i];
  }
}

// The 3D force loop. Every particle's sum has one order, the pair order of its pairs, then its
// walls: thread t sets its particles' sums to zero (unless kick_drift did), adds the cross pairs
// of the threads before it (their pairs (i, j) come first in pair order), then its own pairs block
// by block, each chunk's walls as soon as the chunk's pairs are done (a chunk's particles have no
// pair in a later chunk but as its i). With T > 1 a first round computes the cross pairs, each
// thread an equal piece of them in pair order; the second round splits as split_force_loop_3d
// does. No sum depends on T.
template <class Law, bool Friction>
void Engine::forces_3d() {
  const std::size_t n = p_.size();
  if (listing_by_rows()) xyzr_.resize(4 * n + 4);  // 32-byte aligned rows (copy_rows_3d)
  auto* rows = reinterpret_cast<double*>((reinterpret_cast<std::uintptr_t>(xyzr_.data()) + 31) & ~std::uintptr_t{31});
  const PairArrays3 a = pair_arrays_3d(list_, p_, dvx_, dvy_, dvz_, rows);
  const ContactCoefficients coefficients{eta_, kappa_, params_.mu, dt_};
  split_force_loop_3d();
  chunk_contacts_.resize(list_.chunk_blocks.size() - 1);
  pair_stats_.assign(list_.chunk_blocks.back(), ContactStats{});
  wall_stats_.assign(blocks_of(n, kParticleBlock), ContactStats{});
  block_plate_.assign(wall_stats_.size(), 0.0);
  if (team_.size() > 1) {
    auto cross_round = [&](int t, int T) {
      const auto u = static_cast<std::size_t>(t);
      copy_rows_3d(p_, std::min(n, force_chunks_[u] * list_.chunk), std::min(n, force_chunks_[u + 1] * list_.chunk), rows);
      const auto [c0, c1] = share_of(cross_pairs_.size(), t, T);
      with_widest_simd([&]() SWELLDEM_INLINE {
        cross_pair_forces_3d<Law, Friction>(cross_pairs_.data() + c0, c1 - c0, a, coefficients, cross_forces_[u]);
      });
    };
    team_.run(cross_round);
  }
  auto own_round = [&](int t, int) {
    const auto started = std::chrono::steady_clock::now();
    const auto u = static_cast<std::size_t>(t);
    const std::size_t k0 = force_chunks_[u], k1 = force_chunks_[u + 1];
    const std::size_t i0 = std::min(n, k0 * list_.chunk), i1 = std::min(n, k1 * list_.chunk);
    if (team_.size() == 1) copy_rows_3d(p_, i0, i1, rows);
    if (!sums_zeroed_) zero_sums_3d<Friction>(i0, i1, p_);
    for (const std::vector<CrossPairForce>& piece : cross_forces_)  // in pair order
      for (const CrossPairForce& f : piece)
        if (f.j >= i0 && f.j < i1) {
          a.fx[f.j] += f.force.x;
          a.fy[f.j] += f.force.y;
          a.fz[f.j] += f.force.z;
          if constexpr (Friction) {
            a.tx[f.j] += f.torque.x;
            a.ty[f.j] += f.torque.y;
            a.tz[f.j] += f.torque.z;
          }
        }
    for (std::size_t k = k0; k < k1; ++k) {
      double contacts = 0.0;  // the chunk's touching pairs and wall contacts, for the next split
      for (std::size_t g = list_.chunk_blocks[k]; g < list_.chunk_blocks[k + 1]; ++g) {
        const std::size_t from = list_.chunk_pairs[k] + (g - list_.chunk_blocks[k]) * kPairBlock;
        const std::size_t to = std::min(list_.chunk_pairs[k + 1], from + kPairBlock);
        with_widest_simd([&]() SWELLDEM_INLINE {
          pair_stats_[g] = pair_forces_3d<Law, Friction>(from, to, a, coefficients, i1);
        });
        contacts += static_cast<double>(pair_stats_[g].pair_contacts);
      }
      const std::size_t c0 = k * list_.chunk, c1 = std::min(n, (k + 1) * list_.chunk);
      for (std::size_t b = c0 / kParticleBlock; b < blocks_of(c1, kParticleBlock); ++b) {
        wall_forces_3d<Law, Friction>(b * kParticleBlock, std::min(n, (b + 1) * kParticleBlock), wall_stats_[b],
                                      block_plate_[b]);
        contacts += static_cast<double>(wall_stats_[b].wall_contacts);
      }
      chunk_contacts_[k] = contacts;
    }
    thread_seconds_[u] += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  team_.run(own_round);
  ++split_evaluations_;
  stats_ = block_totals(pair_stats_, wall_stats_, block_plate_, plate_.contact_force);
}

// The walls in 3D: the cylinder (slot 0), the floor and the plate of particles [i0, i1)
// (any plane of planes() that is present), with their statistics and the plate's force. Body by
// body, in that order (the order of a particle's wall forces), in the pairs' three stages: the
// candidates' overlaps (the body's neighbour index in the block) and the touching ones listed,
// the law on them alone (contiguous: it vectorises as the pairs' does), then each added to its
// particle and to the statistics in particle order.
template <class Law, bool Friction>
void Engine::wall_forces_3d(std::size_t i0, std::size_t i1, ContactStats& s, double& plate_force) {
  const Walls& W = params_.walls;
  const WallArrays3 a = wall_arrays_3d(p_, dvx_, dvy_, dvz_, W.k);
  const ContactCoefficients q{eta_, kappa_, params_.mu_wall, dt_};
  thread_local WallContacts3 o;
  // The candidates of body w in [i0, i1): its neighbour index's (a sorted range).
  auto candidates = [&](std::size_t w) -> std::pair<const std::int32_t*, std::size_t> {
    const std::vector<std::int32_t>& near = list_.wall_near[w];
    const auto lo = std::lower_bound(near.begin(), near.end(), static_cast<std::int32_t>(i0));
    const auto hi = std::lower_bound(lo, near.end(), static_cast<std::int32_t>(i1));
    return {near.data() + (lo - near.begin()), static_cast<std::size_t>(hi - lo)};
  };
  // One body: its touching candidates listed by `touching`, their forces added to the particles.
  auto body = [&](std::size_t w, const WallBody3& b, const auto& touching) {
    double* hist = ftw_[w].data();
    const std::pair<const std::int32_t*, std::size_t> listed = candidates(w);
    const std::int32_t* near = listed.first;
    const std::size_t count = listed.second;
    with_widest_simd([&]() SWELLDEM_INLINE {
      const std::size_t m =
          touching(count, [near](std::size_t c) SWELLDEM_INLINE { return static_cast<std::size_t>(near[c]); });
      if constexpr (Friction) {
        gather_histories_3d(o.i, m, hist, o.hx, o.hy, o.hz);
        for (std::size_t c = 0; c < count; ++c) drop_history(hist, static_cast<std::size_t>(near[c]));
      }
      wall_contact_forces_3d<Law, Friction>(m, a, b, q, o);
      const double fn = add_wall_contacts_3d<Friction>(m, a, hist, o, s);
      if (w == 3) plate_force += fn;  // the plate's force (the block's only sum of it)
    });
  };
  if (W.cylinder) {  // overlap r - (R - rho), normal radial outwards
    const double R = 0.5 * W.width;
    body(0, WallBody3{0.0, 0.0}, [&](std::size_t count, const auto& at) SWELLDEM_INLINE {
      return touching_cylinder_3d(count, at, a, R, o);
    });
  }
  std::array<Plane, 4> bodies = planes(W, plate_);
  bodies[3].dvy = plate_dv_;
  for (std::size_t w = 0; w < bodies.size(); ++w) {
    const Plane& pl = bodies[w];
    if (!pl.present) continue;
    body(w, WallBody3{pl.vy, pl.dvy}, [&](std::size_t count, const auto& at) SWELLDEM_INLINE {
      return touching_plane_3d(count, at, a, pl, o);
    });
  }
}

}  // namespace swelldem::dem
