// dem/contact.hpp — what a contact law is given and returns, and the parts the laws share.
//
// A contact law turns the kinematics of one contact (overlap, approach and slip rates, the pair's
// effective stiffness, radius and mass) into its forces: the normal force with its damping and the
// tangential force with its cap. The engine computes the kinematics for every kind of contact
// (particle-particle, particle-wall, particle-plate: the geometry of the bodies) and hands each to
// the law's interact(), so a law holds its whole interaction in its own file pair and the engine's
// force loop, templated on the law, inlines it: no virtual call, no branch on the law.
// The parts below are shared by the laws that use them (both laws here):
//  * the normal viscous damping eta sqrt(m* k_n) d(delta)/dt, eta set by a restitution
//    coefficient (contact_laws.hpp: damping_for_restitution), the total never attractive;
//  * the incremental tangential spring k_t = kappa k_n (Mindlin's ratio, kappa(nu)) with a
//    Coulomb cap mu F_n; its history is the force along the in-plane tangent, kept per contact.
// Every function here is inline and is compiled with the force loop (engine.cpp, under its
// floating-point options: no contraction into FMA, so every instruction set gives the same bits).
#pragma once

#include <cmath>

namespace swelldem::dem {

// What a law's normal part returns for one overlap: force and tangent stiffness.
struct NormalResponse {
  double force;      // N, repulsive, >= 0
  double stiffness;  // N/m, dF/d delta at this overlap (time step, damping, k_t)
};

// The kinematics of one contact (a wall or the plate is a body j with R* = r_i, m* = m_i).
struct ContactKinematics {
  bool touch;    // the bodies overlap (when not, every force is 0 and the history is dropped)
  double kc;     // contact stiffness, contact_stiffness(k_i, k_j) (law's unit)
  double rstar;  // m, effective radius r_i r_j / (r_i + r_j)
  double mstar;  // kg, effective mass m_i m_j / (m_i + m_j)
  double delta;  // m, overlap (0 when not touching)
  double vn;     // m/s, -d(delta)/dt at the end of the step (predicted): > 0 when separating
  double vt;     // m/s, slip rate along the tangent at the contact point (used with friction only)
};

// The coefficients a scene sets for every contact of a kind.
struct ContactCoefficients {
  double eta;    // normal damping coefficient (damping_for_restitution)
  double kappa;  // k_t / k_n
  double mu;     // Coulomb friction coefficient
  double dt;     // s, the step over which the slip rate acts (0: no tangential increment)
};

// What a law returns for one contact.
struct ContactForce {
  double normal;      // N, >= 0, along the normal from j to i (0 when not touching)
  double tangential;  // N, along the tangent t = (-n_y, n_x); the contact's new history when touching
  double stiffness;   // N/m, the normal tangent stiffness k_n at this overlap
};

// F_n - eta sqrt(m* k_n) (-d delta/dt), never attractive, 0 when not touching.
inline double damped_normal_force(const NormalResponse& e, const ContactKinematics& c, double eta) {
  const double fn = e.force - eta * std::sqrt(c.mstar * e.stiffness) * c.vn;
  return c.touch && fn > 0.0 ? fn : 0.0;  // no attraction
}

// The incremental tangential spring: history + k_t v_t dt with k_t = kappa k_n, capped at
// +-cap (Coulomb: cap = mu F_n).
inline double capped_tangential_force(double history, double kappa, double kn, double vt, double dt, double cap) {
  const double f = history + kappa * kn * vt * dt;
  return f > cap ? cap : (f < -cap ? -cap : f);
}

}  // namespace swelldem::dem
