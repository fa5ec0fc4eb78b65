#include "swelldem/material.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem {
namespace {
void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok) throw InputError(fmt::format("invalid parameter {} = {}: must be {}", name, value, rule));
}
}  // namespace

void check_x(double x) { require(std::isfinite(x) && x >= 0.0, "x", x, "finite and >= 0"); }

SwellingLaw::SwellingLaw(double alpha_r_) : alpha_r(alpha_r_) {
  require(std::isfinite(alpha_r) && alpha_r >= 0.0, "alpha_r", alpha_r, "finite and >= 0");
}

double SwellingLaw::volume_ratio(double x) const { return 1.0 + alpha_r * x; }

// eq. 1
double SwellingLaw::radius(double r0, double x) const { return r0 * std::cbrt(1.0 + alpha_r * x); }

// eq. 1, differentiated: dr/r = alpha_r dx / (3 (1 + alpha_r x))
double SwellingLaw::dlnr_dx(double x) const { return alpha_r / (3.0 * (1.0 + alpha_r * x)); }
double SwellingLaw::dx_for_dlnr(double dlnr, double x) const { return 3.0 * dlnr * (1.0 + alpha_r * x) / alpha_r; }

SofteningLaw::SofteningLaw(double k0_, double beta_k_, double gamma_k_)
    : k0(k0_), beta_k(beta_k_), gamma_k(gamma_k_) {
  require(std::isfinite(k0) && k0 > 0.0, "k0", k0, "> 0");
  require(beta_k > 0.0 && beta_k <= 1.0, "beta_k", beta_k, "in (0, 1]");
  require(std::isfinite(gamma_k) && gamma_k >= 0.0, "gamma_k", gamma_k, ">= 0");
}

// eq. 2 divided by k0
double SofteningLaw::ratio(double x) const {
  return beta_k + (1.0 - beta_k) * std::exp(-gamma_k * x);
}

// eq. 2
double SofteningLaw::stiffness(double x) const { return k0 * ratio(x); }

double SofteningLaw::dstiffness_dx(double x) const {
  return -k0 * (1.0 - beta_k) * gamma_k * std::exp(-gamma_k * x);
}

GrowthLaw::GrowthLaw(double x_max_, double tau_) : x_max(x_max_), tau(tau_) {
  require(std::isfinite(x_max) && x_max >= 0.0, "x_max", x_max, ">= 0");
  require(std::isfinite(tau) && tau > 0.0, "tau", tau, "> 0");
}

// eq. 3
double GrowthLaw::x(double t) const { return x_max * -std::expm1(-t / tau); }

double GrowthLaw::t_of_x(double x_) const {
  if (!(x_ >= 0.0 && x_ < x_max))
    throw InputError(fmt::format("x = {} is outside [0, x_max = {}) where eq. 3 can be inverted", x_, x_max));
  return -tau * std::log1p(-x_ / x_max);
}

double sphere_mass(double rho, double r) { return rho * (4.0 / 3.0) * std::numbers::pi * r * r * r; }

double sphere_inertia(double mass, double r) { return 0.4 * mass * r * r; }

}  // namespace swelldem
