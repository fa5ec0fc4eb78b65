// fit/parameter.hpp — the three parameters of eq. 2, k(x) = k0 [β_k + (1 − β_k) e^(−γ_k x)], by name.
//
// What the user fixes, what the fit estimates and what the reports print come one per parameter.
// A value per parameter is a PerParameter<T> whose fields are named as the paper names the
// parameters (k0, beta_k, gamma_k), so that `fixed.beta_k` or `parameters.k0.se` says what it is;
// a loop over the three runs through kParameters and operator[](Parameter). Positions 0, 1, 2 are
// left to the solver's parameter blocks and to the 3×3 covariance of (k0, beta_k, gamma_k), and
// index() is the one place that maps a Parameter to its position there.
#pragma once

#include <array>
#include <optional>
#include <string>

namespace swelldem::fit {

enum class Parameter { k0, beta_k, gamma_k };  // k0 in N/m², beta_k and gamma_k without unit

// The three, in the order of the covariance and of every printed list.
inline constexpr std::array<Parameter, 3> kParameters = {Parameter::k0, Parameter::beta_k, Parameter::gamma_k};

// "k0", "beta_k", "gamma_k": the names of the command line (--fix, --free), the JSON and the reports.
constexpr const char* parameter_name(Parameter p) {
  return p == Parameter::k0 ? "k0" : p == Parameter::beta_k ? "beta_k" : "gamma_k";
}

// The parameter a name names; nullopt when it names none.
inline std::optional<Parameter> parameter_named(const std::string& name) {
  for (Parameter p : kParameters)
    if (name == parameter_name(p)) return p;
  return std::nullopt;
}

// The bounds of eq. 2: k0 > 0, 0 < beta_k <= 1, gamma_k >= 0 (a fixed value, an interval's ends).
constexpr bool within_bounds(Parameter p, double v) {
  return p == Parameter::k0 ? v > 0 : p == Parameter::beta_k ? (v > 0 && v <= 1) : v >= 0;
}
constexpr const char* bounds_text(Parameter p) {
  return p == Parameter::k0 ? "k0 > 0" : p == Parameter::beta_k ? "0 < beta_k <= 1" : "gamma_k >= 0";
}

// The row and column of p in the solver's vectors and in the covariance of (k0, beta_k, gamma_k).
constexpr int index(Parameter p) { return static_cast<int>(p); }

// One T per parameter of eq. 2.
template <class T>
struct PerParameter {
  T k0{}, beta_k{}, gamma_k{};

  constexpr T& operator[](Parameter p) { return p == Parameter::k0 ? k0 : p == Parameter::beta_k ? beta_k : gamma_k; }
  constexpr const T& operator[](Parameter p) const {
    return p == Parameter::k0 ? k0 : p == Parameter::beta_k ? beta_k : gamma_k;
  }
  bool operator==(const PerParameter&) const = default;
};

}  // namespace swelldem::fit
