#include "swelldem/dem/contact_hertz_mindlin.hpp"

namespace swelldem::dem {

// Integral of F_n = (4/3) k_c sqrt(R*) delta^(3/2) from 0 to delta.
double HertzMindlin::energy(double kc, double rstar, double delta) {
  return (8.0 / 15.0) * kc * std::sqrt(rstar) * delta * delta * std::sqrt(delta);
}

// delta = (3 F / (4 k_c sqrt(R*)))^(2/3)
double HertzMindlin::overlap(double kc, double rstar, double force) {
  return std::cbrt(std::pow(3.0 * force / (4.0 * kc * std::sqrt(rstar)), 2.0));
}

}  // namespace swelldem::dem
