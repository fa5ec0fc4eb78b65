#include "swelldem/dem/contact_laws.hpp"

#include <cmath>
#include <mutex>
#include <tuple>

#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem::dem {

const std::vector<ContactLawInfo>& contact_laws() {
  static const std::vector<ContactLawInfo> laws = [] {
    std::vector<ContactLawInfo> v;
    std::apply([&](auto... law) { (v.push_back({ContactLaw(v.size()), law.name, law.summary}), ...); },
               ContactLawTypes{});
    return v;
  }();
  return laws;
}

std::vector<std::string> contact_law_names() {
  std::vector<std::string> names;
  for (const auto& l : contact_laws()) names.emplace_back(l.name);
  return names;
}

ContactLaw contact_law_from_name(std::string_view name) {
  for (const auto& l : contact_laws())
    if (l.name == name) return l.law;
  throw InputError(fmt::format("unknown contact law '{}': known laws are {}", name,
                               fmt::join(contact_law_names(), ", ")));
}

std::string_view to_string(ContactLaw law) { return contact_laws().at(static_cast<std::size_t>(law)).name; }

double exponent(ContactLaw law) {
  return with_contact_law(law, [](auto l) { return decltype(l)::exponent; });
}

double kappa(double nu) {
  if (!(nu >= 0.0 && nu < 0.5)) throw InputError(fmt::format("invalid Poisson ratio nu = {}: must be in [0, 0.5)", nu));
  return 2.0 * (1.0 - nu) / (2.0 - nu);
}

namespace {
// Dimensionless head-on collision (delta = L xi, t = T s with L/T = v0 and
// m v0^2 / L = K L^n):  xi'' = -xi^n - eta sqrt(n) xi^((n-1)/2) xi',
// xi(0) = 0, xi'(0) = 1. The total force is clamped at zero (no attraction);
// the bodies separate when it reaches zero (or xi returns to 0), and the
// restitution is the separation speed. RK4 with a fixed small step.
double collide(double n, double eta, double h) {
  const double c = eta * std::sqrt(n);
  const bool hertz = n == 1.5;
  // xi^n + c xi^((n-1)/2) v, the unclamped dimensionless force (n = 1 or 3/2)
  auto raw = [&](double xi, double v) {
    if (xi <= 0.0) return 0.0;
    if (!hertz) return xi + c * v;
    const double q = std::sqrt(std::sqrt(xi));
    return xi * q * q + c * q * v;
  };
  auto force = [&](double xi, double v) {
    const double f = raw(xi, v);
    return f > 0.0 ? f : 0.0;
  };
  double xi = 0.0, v = 1.0;
  for (long step = 0; step < 10'000'000; ++step) {
    const double k1x = v, k1v = -force(xi, v);
    const double k2x = v + 0.5 * h * k1v, k2v = -force(xi + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = -force(xi + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = -force(xi + h * k3x, v + h * k3v);
    const double xi1 = xi + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double v1 = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (v1 < 0.0) {
      // Separation: force back to zero while receding, or the overlap closes.
      const double f1 = raw(xi1, v1);
      if (f1 <= 0.0) {
        const double f0 = raw(xi, v);
        const double w = (f0 > 0.0) ? f0 / (f0 - f1) : 0.0;  // linear interpolation to the zero of the force
        return -(v + w * (v1 - v));
      }
    }
    xi = xi1;
    v = v1;
  }
  return 0.0;
}
}  // namespace

double restitution_for_damping(ContactLaw law, double eta) {
  if (!(eta >= 0.0 && std::isfinite(eta))) throw InputError(fmt::format("invalid damping eta = {}: must be >= 0", eta));
  if (eta == 0.0) return 1.0;
  return collide(exponent(law), eta, 2e-4);
}

namespace {
// eta(e) by bisection on the integrated collision: some 40 integrations, about 30 ms.
double solve_damping(ContactLaw law, double e) {
  // restitution_for_damping decreases with eta: bracket by doubling, then bisect.
  double hi = 0.01;
  while (restitution_for_damping(law, hi) > e) {
    hi *= 2.0;
    if (hi > 1e4)
      throw InputError(fmt::format("restitution coefficient {} is too small to reach with viscous damping", e));
  }
  double lo = hi == 0.01 ? 0.0 : 0.5 * hi;
  for (int it = 0; it < 36; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (restitution_for_damping(law, mid) > e)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

double damping_for_restitution(ContactLaw law, double e) {
  if (!(e > 0.0 && e <= 1.0))
    throw InputError(fmt::format("invalid restitution coefficient {}: must be in (0, 1] (1 = no damping)", e));
  if (e == 1.0) return 0.0;
  // Every engine asks (a preparation builds three), so the answers are remembered: a pure function
  // of (law, e), the same bits whether computed or recalled.
  static std::mutex mutex;
  static std::vector<std::tuple<ContactLaw, double, double>> known;  // law, e, eta
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [l, ek, eta] : known)
      if (l == law && ek == e) return eta;
  }
  const double eta = solve_damping(law, e);
  const std::lock_guard<std::mutex> lock(mutex);
  known.emplace_back(law, e, eta);
  return eta;
}

}  // namespace swelldem::dem
