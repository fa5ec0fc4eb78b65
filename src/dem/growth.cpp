#include "swelldem/dem/growth.hpp"

#include <algorithm>
#include <cmath>

#include "swelldem/dem/widest_simd.hpp"

namespace swelldem::dem {
namespace {
// to[i] = from[i] * factor, i < n (one array at a time: a loop the compiler vectorises, for the
// widest instruction set the CPU has; one multiplication, the same bits in each).
SWELLDEM_INLINE inline void scale_array(const double* __restrict from, double factor, double* __restrict to, std::size_t n) {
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
  advance(x, engine.step_count());
  update(engine);
}

void Growth::step(Engine& engine, double x) {
  if (x == x_) return engine.step();
  advance(x, engine.step_count() + 1);
  const Factors f = factors();
  Particles& p = engine.particles();
  engine.step([&](std::size_t i0, std::size_t i1) { scale(f, p, i0, i1); }, extremes(f));
}

void Growth::update(Engine& engine) {
  const Factors f = factors();
  Particles& p = engine.particles();
  engine.update_particles([&](std::size_t i0, std::size_t i1) { scale(f, p, i0, i1); });
  engine.materials_changed(extremes(f));
}

void Growth::advance(double x, long steps) {
  check_x(x);
  dx_per_step_ = (x - x_) / static_cast<double>(std::max(1L, steps - last_step_));
  last_step_ = steps;
  x_ = x;
}

Growth::Factors Growth::factors() const {
  const double volume = swelling_.volume_ratio(x_);  // 1 + alpha_r x: mass ratio at constant density
  const double f = std::cbrt(volume);                // eq. 1: r / r0
  const double inv_vol = 1.0 / volume;
  return {f, volume, inv_vol, inv_vol / (f * f), softening_.ratio(x_)};  // I = 2/5 m r²; eq. 2: k / k0
}

void Growth::scale(const Factors& f, Particles& p, std::size_t i0, std::size_t i1) const {
  with_widest_simd([&]() SWELLDEM_INLINE {
    scale_array(r0_.data() + i0, f.radius, p.r.data() + i0, i1 - i0);
    scale_array(m0_.data() + i0, f.mass, p.m.data() + i0, i1 - i0);
    scale_array(inv_m0_.data() + i0, f.inv_mass, p.inv_m.data() + i0, i1 - i0);
    scale_array(inv_I0_.data() + i0, f.inv_inertia, p.inv_I.data() + i0, i1 - i0);
    scale_array(k0_.data() + i0, f.stiffness, p.k.data() + i0, i1 - i0);
  });
}

// Each array is scaled by one positive factor, and rounding is monotone (a <= b gives
// fl(a f) <= fl(b f)): the scaled arrays' extremes are the x = 0 extremes scaled, bit for bit,
// so the engine need not scan for them.
Engine::MaterialExtremes Growth::extremes(const Factors& f) const {
  const Engine::MaterialExtremes& e0 = extremes0_;
  return {e0.m_min * f.mass, e0.k_max * f.stiffness, e0.r_min * f.radius, e0.r_max * f.radius};
}

}  // namespace swelldem::dem
