// dem/contact_linear.hpp — the linear contact law F_n = k_c delta.
//
// Used by the verification against the paper's 1D model (eqs. 4-6), whose
// single contact is linear: K(x) u = 2 r0 p. With this law the particle
// stiffness k is a spring constant in N/m (not N/m² as for Hertz), so the
// scene's k0 must be given in N/m when contact_law = "linear". Damping and the
// tangential part are those of the Hertz-Mindlin law (DampedMindlin, contact.hpp): normal viscous
// damping eta sqrt(m* k_c) d(delta)/dt, an incremental tangential spring
// k_t = kappa k_c with a Coulomb cap mu F_n.
#pragma once

#include <string_view>

#include "swelldem/dem/contact.hpp"

namespace swelldem::dem {

struct LinearSpring : DampedMindlin<LinearSpring> {
  static constexpr std::string_view name = "linear";
  static constexpr std::string_view summary =
      "linear spring F_n = k_c delta, k in N/m (the 1D model's contact, for verification)";
  static constexpr double exponent = 1.0;

  // kc: contact stiffness (N/m), rstar unused (the law is size-independent), delta > 0 (m).
  static NormalResponse normal(double kc, double /*rstar*/, double delta) { return {kc * delta, kc}; }
  // (1/2) k_c delta^2
  static double energy(double kc, double rstar, double delta);
  // F / k_c
  static double overlap(double kc, double rstar, double force);
};

}  // namespace swelldem::dem
