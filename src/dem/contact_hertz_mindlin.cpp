#include "swelldem/dem/contact_hertz_mindlin.hpp"

namespace swelldem::dem {

// Integral of F_n = (4/3) k_c sqrt(R*) delta^(3/2) from 0 to delta.
double HertzMindlin::energy(double kc, double rstar, double delta) {
  return (8.0 / 15.0) * kc * std::sqrt(rstar) * delta * delta * std::sqrt(delta);
}

}  // namespace swelldem::dem
