// dem/contact_laws.hpp — the registry of contact laws, and what every law shares.
//
// Every law is a stateless struct in its own file pair (contact_hertz_mindlin,
// contact_linear) with a name, a one-line summary, the exponent n of
// F_n = K delta^n, normal() (force and tangent stiffness at an overlap),
// interact<Friction>() (the whole interaction of one contact from its
// kinematics: normal force, damping, tangential spring and its cap; a law
// with this engine's damping and spring inherits it from DampedMindlin,
// contact.hpp), energy() and overlap() (the inverse of the force).
// ContactLawTypes below is the one registry: scene files name a law by its
// `name`, `--help` lists the summaries, and the engine instantiates its force
// loop for the law's type through with_contact_law(), so the hot loop never
// branches on the law. Adding a law = its file pair and its registration here
// (one enum value and, at the same index, its type in ContactLawTypes).
// Shared here:
//  * kappa(nu): Mindlin's ratio of tangential to normal stiffness, 2(1-nu)/(2-nu);
//  * contact_stiffness(k_i, k_j): the harmonic mean every contact uses;
//  * the normal viscous damping set by a restitution coefficient e. The
//    damping force is eta * sqrt(m* k_n(delta)) * d(delta)/dt, with k_n the
//    law's tangent stiffness. For F_n = K delta^n this makes the collision
//    self-similar (Tsuji et al. 1992 for n = 3/2): e depends on eta only, not
//    on the impact speed, the masses or the stiffness. eta(e) is found by
//    integrating the dimensionless collision once (RK4, bisection), with the
//    same clamp as the engine (no attractive force), so the set e is what a
//    collision in the engine gives, to the engine's integration error.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "swelldem/dem/contact_hertz_mindlin.hpp"
#include "swelldem/dem/contact_linear.hpp"

namespace swelldem::dem {

// Past the file boundary a law is this enum; its value is the index in ContactLawTypes.
enum class ContactLaw { hertz_mindlin, linear };
using ContactLawTypes = std::tuple<HertzMindlin, LinearSpring>;

// Calls f(Law{}) with the law's type: the compile-time dispatch the engine's loops use.
template <std::size_t I = 0, class F>
decltype(auto) with_contact_law(ContactLaw law, F&& f) {
  using Law = std::tuple_element_t<I, ContactLawTypes>;
  if constexpr (I + 1 == std::tuple_size_v<ContactLawTypes>) {
    return std::forward<F>(f)(Law{});
  } else {
    if (static_cast<std::size_t>(law) == I) return std::forward<F>(f)(Law{});
    return with_contact_law<I + 1>(law, std::forward<F>(f));
  }
}

struct ContactLawInfo {
  ContactLaw law;
  std::string_view name;
  std::string_view summary;
};
// Every registered law, in enum order.
const std::vector<ContactLawInfo>& contact_laws();

// Throws InputError listing the known names when `name` is not one.
ContactLaw contact_law_from_name(std::string_view name);
std::string_view to_string(ContactLaw law);
std::vector<std::string> contact_law_names();
double exponent(ContactLaw law);  // n in F_n = K delta^n

// The contact stiffness of two bodies of stiffness k_i and k_j: their harmonic mean
// k_c = 2 k_i k_j / (k_i + k_j).
inline double contact_stiffness(double ki, double kj) { return 2.0 * ki * kj / (ki + kj); }

// Mindlin: k_t / k_n = 2(1 - nu)/(2 - nu). Throws InputError unless 0 <= nu < 0.5.
double kappa(double nu);

// eta such that a head-on collision has restitution e (0 < e <= 1; e = 1 -> 0). Computed once per
// (law, e) in a process (about 30 ms), then remembered (thread-safe).
double damping_for_restitution(ContactLaw law, double e);
// The inverse map: restitution of the dimensionless collision for a given eta >= 0.
double restitution_for_damping(ContactLaw law, double eta);

}  // namespace swelldem::dem
