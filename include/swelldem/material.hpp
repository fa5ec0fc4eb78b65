// material.hpp — the particle-scale material model of the paper (eqs. 1–3).
//
// One governing variable x >= 0 (e.g. water content as a fraction) drives both
// swelling (eq. 1, radius) and softening (eq. 2, stiffness); eq. 3 gives x as a
// function of time. The laws are small value types validated at construction,
// so an invalid parameter is rejected once, with its name and value, and the
// hot DEM loop can evaluate them without checks. Units are SI.
#pragma once

namespace swelldem {

// eq. 1: r(x) = r0 (1 + alpha_r x)^(1/3). Particle volume is linear in x.
struct SwellingLaw {
  double alpha_r = 1.0;

  explicit SwellingLaw(double alpha_r = 1.0);
  double radius(double r0, double x) const;   // eq. 1
  double volume_ratio(double x) const;        // (r/r0)^3 = 1 + alpha_r x
  double dlnr_dx(double x) const;             // d ln r / dx of eq. 1 = alpha_r / (3 (1 + alpha_r x))
  double dx_for_dlnr(double dlnr, double x) const;  // the dx that grows r by the fraction dlnr at x (alpha_r > 0)
};

// eq. 2: k(x) = k0 [beta_k + (1 - beta_k) exp(-gamma_k x)].
struct SofteningLaw {
  double k0 = 4.29e8;    // N/m², stiffness at x = 0
  double beta_k = 0.01;  // k(inf)/k0, in (0, 1]
  double gamma_k = 12;   // softening rate, >= 0

  SofteningLaw(double k0, double beta_k, double gamma_k);
  double stiffness(double x) const;            // eq. 2
  double ratio(double x) const;                // k(x)/k0
  double dstiffness_dx(double x) const;        // derivative of eq. 2
  bool operator==(const SofteningLaw&) const = default;
};

// eq. 3: x(t) = x_max (1 - exp(-t/tau)).
struct GrowthLaw {
  double x_max = 0.5;
  double tau = 1.0;

  GrowthLaw(double x_max, double tau);
  double x(double t) const;                    // eq. 3
  double t_of_x(double x) const;               // inverse of eq. 3, x < x_max
};

// Constant density: mass and moment of inertia of a solid sphere at x.
double sphere_mass(double rho, double r);
double sphere_inertia(double mass, double r);  // (2/5) m r²

// Throws InputError naming the parameter when x < 0 or x is not finite.
void check_x(double x);

}  // namespace swelldem
