#include "swelldem/dem/growth.hpp"

#include <algorithm>
#include <cmath>

#include "swelldem/dem/widest_simd.hpp"

namespace swelldem::dem {
namespace {
// to[i] = from[i] * factor, i < n (one array at a time: a loop the compiler vectorises, for the
// widest instruction set the CPU has; one multiplication, the same bits in each).
SWELLDEM_INLINE inline void scale(const double* __restrict from, double factor, double* __restrict to, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) to[i] = from[i] * factor;
}
}  // namespace

Growth::Growth(const SwellingLaw& swelling, const SofteningLaw& softening, const Particles& p)
    : swelling_(swelling),
      softening_(softening),
      r0_(p.r),
      m0_(p.m),
      inv_m0_(p.inv_m),
      inv_I0_(p.inv_I),
      k0_(p.k),
      extremes0_(Engine::extremes_of(p)) {}

void Growth::apply(Engine& engine, double x) {
  if (x == x_) return;  // no stiffness or radius update when x did not change
  check_x(x);
  const long steps = engine.step_count();
  dx_per_step_ = (x - x_) / static_cast<double>(std::max(1L, steps - last_step_));
  last_step_ = steps;
  x_ = x;
  update(engine);
}

void Growth::update(Engine& engine) {
  const double x = x_;
  const double volume = swelling_.volume_ratio(x);      // 1 + alpha_r x: mass ratio at constant density
  const double f = std::cbrt(volume);                    // eq. 1: r / r0
  const double kr = softening_.ratio(x);                 // eq. 2: k / k0
  const double inv_vol = 1.0 / volume, inv_inertia = inv_vol / (f * f);  // I = 2/5 m r²
  Particles& p = engine.particles();
  engine.update_particles([&](std::size_t i0, std::size_t i1) {
    with_widest_simd([&]() SWELLDEM_INLINE {
      scale(r0_.data() + i0, f, p.r.data() + i0, i1 - i0);
      scale(m0_.data() + i0, volume, p.m.data() + i0, i1 - i0);
      scale(inv_m0_.data() + i0, inv_vol, p.inv_m.data() + i0, i1 - i0);
      scale(inv_I0_.data() + i0, inv_inertia, p.inv_I.data() + i0, i1 - i0);
      scale(k0_.data() + i0, kr, p.k.data() + i0, i1 - i0);
    });
  });
  // Each array is scaled by one positive factor, and rounding is monotone (a <= b gives
  // fl(a f) <= fl(b f)): the scaled arrays' extremes are the x = 0 extremes scaled, bit for bit,
  // so the engine need not scan for them.
  const Engine::MaterialExtremes& e0 = extremes0_;
  engine.materials_changed({e0.m_min * volume, e0.k_max * kr, e0.r_min * f, e0.r_max * f});
}

}  // namespace swelldem::dem
