#include "swelldem/dem/growth.hpp"

#include <algorithm>
#include <cmath>

namespace swelldem::dem {

Growth::Growth(const SwellingLaw& swelling, const SofteningLaw& softening, const Particles& p)
    : swelling_(swelling), softening_(softening), r0_(p.r), m0_(p.m), inv_m0_(p.inv_m), inv_I0_(p.inv_I), k0_(p.k) {}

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
    for (std::size_t i = i0; i < i1; ++i) {
      p.r[i] = r0_[i] * f;
      p.m[i] = m0_[i] * volume;
      p.inv_m[i] = inv_m0_[i] * inv_vol;
      p.inv_I[i] = inv_I0_[i] * inv_inertia;
      p.k[i] = k0_[i] * kr;
    }
  });
  engine.materials_changed();
}

}  // namespace swelldem::dem
