// dem/contact_hertz_mindlin.hpp — the default DEM contact law.
//
// Hertz normal force between two elastic spheres, written with the paper's
// particle stiffness k (N/m², eq. 2) in place of the elastic modulus:
//   F_n = (4/3) k_c sqrt(R*) delta^(3/2),   k_n = dF_n/d delta = 2 k_c sqrt(R* delta),
// R* = r_i r_j / (r_i + r_j) (wall: R* = r_i), k_c the harmonic mean of the two
// bodies' stiffness; normal viscous damping eta sqrt(m* k_n) d(delta)/dt (eta from
// the restitution coefficient, contact_laws.hpp), the total never attractive. The
// tangential part (Mindlin) is the incremental spring k_t = kappa k_n with
// kappa = 2(1 - nu)/(2 - nu) and a Coulomb cap mu F_n: the interaction it inherits
// from DampedMindlin (contact.hpp). The law is a stateless value type whose interact()
// is inline, so the engine's force loop, templated on the law, inlines it: no virtual
// call, one sqrt for F_n.
#pragma once

#include <cmath>
#include <string_view>

#include "swelldem/dem/contact.hpp"

namespace swelldem::dem {

struct HertzMindlin : DampedMindlin<HertzMindlin> {
  static constexpr std::string_view name = "hertz_mindlin";
  static constexpr std::string_view summary =
      "Hertz normal force F_n = (4/3) k_c sqrt(R*) delta^(3/2), k in N/m^2 (the default)";
  // Power of the overlap in F_n (used by the restitution calibration).
  static constexpr double exponent = 1.5;

  // kc: contact stiffness (N/m²), rstar: effective radius (m), delta > 0: overlap (m).
  static NormalResponse normal(double kc, double rstar, double delta) {
    const double a = (4.0 / 3.0) * kc * std::sqrt(rstar * delta);  // (4/3) k_c sqrt(R* delta)
    return {a * delta, 1.5 * a};                                     // F_n; k_n = 2 k_c sqrt(R* delta)
  }
  // Elastic energy stored in the normal spring, integral of F_n: (8/15) k_c sqrt(R*) delta^(5/2).
  static double energy(double kc, double rstar, double delta);
  // The overlap at which the normal force is F (the inverse of normal().force).
  static double overlap(double kc, double rstar, double force);
};

}  // namespace swelldem::dem
