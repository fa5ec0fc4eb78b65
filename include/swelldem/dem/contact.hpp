// dem/contact.hpp — what a contact law is given and returns, and the parts the laws share.
//
// A contact law turns the kinematics of one contact (overlap, approach and slip rates, the pair's
// effective stiffness, radius and mass) into its forces: the normal force with its damping and the
// tangential force with its cap. The engine computes the kinematics for every kind of contact
// (particle-particle, particle-wall, particle-plate: the geometry of the bodies) and hands each to
// the law's interact(), and the engine's force loop, templated on the law, inlines it: no virtual
// call, no branch on the law. A law's file pair holds what is its own (its normal force and
// stiffness, its energy and its inverse); both laws here take the rest of their interaction from
// DampedMindlin below:
//  * the normal viscous damping eta sqrt(m* k_n) d(delta)/dt, eta set by a restitution
//    coefficient (contact_laws.hpp: damping_for_restitution), the total never attractive;
//  * the incremental tangential spring k_t = kappa k_n (Mindlin's ratio, kappa(nu)) with a
//    Coulomb cap mu F_n; its history is the force along the in-plane tangent, kept per contact.
//    In the 3D cell the history is a vector in the contact's tangent plane: each step it is first
//    turned onto the current tangent plane keeping its magnitude (rotated_onto_plane), then
//    incremented by k_t v_t dt and scaled back onto the Coulomb circle |F_t| <= mu F_n.
// interact() has one overload per dimension (ContactKinematics, ContactKinematics3): the same
// normal part, the tangential spring as a scalar along the in-plane tangent or as a vector.
// Every function here is inline and is compiled with the force loop (engine.cpp, under its
// floating-point options: no contraction into FMA, so every instruction set gives the same bits).
#pragma once

#include <cmath>
#include <type_traits>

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

// A vector of the 3D cell (a normal, a slip velocity, a tangential force).
struct Vec3 {
  double x, y, z;
};

// The kinematics of one contact of the 3D cell: as ContactKinematics, the slip velocity of the
// contact point a vector in the tangent plane.
struct ContactKinematics3 {
  bool touch;
  double kc, rstar, mstar, delta, vn;  // as in ContactKinematics
  Vec3 vt;                             // m/s, slip velocity of j's contact point relative to i's, tangential
};

// What a law returns for one contact of the 3D cell.
struct ContactForce3 {
  double normal;      // N, >= 0, along the normal from j to i
  Vec3 tangential;    // N, the tangential force on i (on j: minus it); the new history when touching
  double stiffness;   // N/m, k_n at this overlap
};

// F_n - eta sqrt(m* k_n) (-d delta/dt), never attractive, 0 when not touching.
template <class Kinematics>
inline double damped_normal_force(const NormalResponse& e, const Kinematics& c, double eta) {
  const double fn = e.force - eta * std::sqrt(c.mstar * e.stiffness) * c.vn;
  return c.touch && fn > 0.0 ? fn : 0.0;  // no attraction
}

// The incremental tangential spring: history + k_t v_t dt with k_t = kappa k_n, capped at
// +-cap (Coulomb: cap = mu F_n).
inline double capped_tangential_force(double history, double kappa, double kn, double vt, double dt, double cap) {
  const double f = history + kappa * kn * vt * dt;
  return f > cap ? cap : (f < -cap ? -cap : f);
}

// The spring history h turned onto the tangent plane of the unit normal n keeping its magnitude
// (the contact frame turned since the last step; a history along n itself is dropped).
inline Vec3 rotated_onto_plane(const Vec3& h, const Vec3& n) {
  const double hn = h.x * n.x + h.y * n.y + h.z * n.z;
  const Vec3 t{h.x - hn * n.x, h.y - hn * n.y, h.z - hn * n.z};
  const double h2 = h.x * h.x + h.y * h.y + h.z * h.z, t2 = t.x * t.x + t.y * t.y + t.z * t.z;
  const double s = t2 > 0.0 ? std::sqrt(h2 / t2) : 0.0;
  return {t.x * s, t.y * s, t.z * s};
}

// The 3D incremental spring: history + k_t v_t dt (k_t = kappa k_n), scaled back to magnitude cap
// when longer (Coulomb: cap = mu F_n). `history` is already on the current tangent plane.
inline Vec3 capped_tangential_force(const Vec3& history, double kappa, double kn, const Vec3& vt, double dt, double cap) {
  const double g = kappa * kn * dt;
  const Vec3 f{history.x + g * vt.x, history.y + g * vt.y, history.z + g * vt.z};
  const double f2 = f.x * f.x + f.y * f.y + f.z * f.z;
  const double s = f2 > cap * cap ? cap / std::sqrt(f2) : 1.0;
  return {f.x * s, f.y * s, f.z * s};
}

// A law's whole interaction from its normal part e at the contact's overlap: the normal force
// with viscous damping, and with Friction the incremental tangential spring from the history (a
// scalar along the in-plane tangent in 2D, a vector of the tangent plane in 3D) and its Coulomb
// cap mu F_n.
template <bool Friction, class Kinematics, class History>
inline auto damped_mindlin_contact(const NormalResponse& e, const Kinematics& c, const ContactCoefficients& q,
                                   const History& history) {
  using Force = std::conditional_t<std::is_same_v<History, double>, ContactForce, ContactForce3>;
  const double fn = damped_normal_force(e, c, q.eta);
  History ft{};
  if constexpr (Friction) ft = capped_tangential_force(history, q.kappa, e.stiffness, c.vt, q.dt, q.mu * fn);
  else (void)history;
  return Force{fn, ft, e.stiffness};
}

// What makes a law of its normal part: a law `struct L : DampedMindlin<L>` defines
// L::normal(kc, rstar, delta) and inherits interact<Friction>(kinematics, coefficients, history),
// one contact in the 2D layer (a scalar history) or in the 3D cell (a vector history).
template <class Law>
struct DampedMindlin {
  template <bool Friction>
  static ContactForce interact(const ContactKinematics& c, const ContactCoefficients& q, double history) {
    return damped_mindlin_contact<Friction>(Law::normal(c.kc, c.rstar, c.delta), c, q, history);
  }
  template <bool Friction>
  static ContactForce3 interact(const ContactKinematics3& c, const ContactCoefficients& q, const Vec3& history) {
    return damped_mindlin_contact<Friction>(Law::normal(c.kc, c.rstar, c.delta), c, q, history);
  }
};

}  // namespace swelldem::dem
