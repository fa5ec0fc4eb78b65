// dem/contact_laws.hpp — choosing a contact law by name, and what every law shares.
//
// A scene names its law ("hertz_mindlin" or "linear"); the engine turns the
// name into a ContactLaw once at set-up and instantiates its force loop for
// that law, so the hot loop never branches on it. Shared here:
//  * kappa(nu): Mindlin's ratio of tangential to normal stiffness, 2(1-nu)/(2-nu);
//  * the normal viscous damping set by a restitution coefficient e. The
//    damping force is eta * sqrt(m* k_n(delta)) * d(delta)/dt, with k_n the
//    law's tangent stiffness. For F_n = K delta^n this makes the collision
//    self-similar (Tsuji et al. 1992 for n = 3/2): e depends on eta only, not
//    on the impact speed, the masses or the stiffness. eta(e) is found by
//    integrating the dimensionless collision once (RK4, bisection), with the
//    same clamp as the engine (no attractive force), so the set e is what a
//    collision in the engine gives, to the engine's integration error.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace swelldem::dem {

enum class ContactLaw { hertz_mindlin, linear };

// Throws InputError listing the known names when `name` is not one.
ContactLaw contact_law_from_name(const std::string& name);
std::string_view to_string(ContactLaw law);
std::vector<std::string> contact_law_names();
double exponent(ContactLaw law);  // n in F_n = K delta^n

// Mindlin: k_t / k_n = 2(1 - nu)/(2 - nu). Throws InputError unless 0 <= nu < 0.5.
double kappa(double nu);

// eta such that a head-on collision has restitution e (0 < e <= 1; e = 1 -> 0).
double damping_for_restitution(ContactLaw law, double e);
// The inverse map: restitution of the dimensionless collision for a given eta >= 0.
double restitution_for_damping(ContactLaw law, double eta);

}  // namespace swelldem::dem
