#include "swelldem/model1d.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/material.hpp"

namespace swelldem {

std::string to_string(Regime regime) {
  switch (regime) {
    case Regime::dilation: return "dilation";
    case Regime::dilation_compaction: return "dilation-compaction";
    case Regime::compaction: return "compaction";
  }
  return "?";
}

Model1d::Model1d(const Model1dParams& params) : params_(params) {
  // Reuse the validation of eqs. 1 and 2: same rules, same messages.
  SofteningLaw(params.K0, params.beta_K, params.gamma_K);
  SwellingLaw(params.alpha_r);
  if (!(std::isfinite(params.p) && params.p >= 0.0))
    throw InputError(fmt::format("invalid parameter p = {}: must be finite and >= 0", params.p));
  if (!(params.K0 > 2.0 * params.p))
    throw InputError(fmt::format(
        "the 1D model needs K0 > 2p, got K0 = {} and p = {} (2p = {}): the contact overlap of eq. 4 "
        "would reach the particle radius",
        params.K0, params.p, 2.0 * params.p));
}

// First term of eq. 6.
double Model1d::eps_swelling(double x) const {
  const auto& q = params_;
  return q.K0 / (q.K0 - 2.0 * q.p) * std::expm1(std::log1p(q.alpha_r * x) / 3.0);
}

// Second term of eq. 6 (the part that is subtracted).
double Model1d::eps_softening(double x) const {
  const auto& q = params_;
  const double e = std::exp(-q.gamma_K * x);
  return 2.0 * q.p / (q.K0 - 2.0 * q.p) * (1.0 - q.beta_K) * (-std::expm1(-q.gamma_K * x)) /
         (q.beta_K + (1.0 - q.beta_K) * e);
}

// eq. 6
double Model1d::eps_n(double x) const { return eps_swelling(x) - eps_softening(x); }

// eq. 7
double Model1d::deps_dx(double x) const {
  const auto& q = params_;
  const double e = std::exp(-q.gamma_K * x);
  const double d = q.beta_K + (1.0 - q.beta_K) * e;
  const double swelling = q.K0 / (q.K0 - 2.0 * q.p) * q.alpha_r / (3.0 * std::pow(1.0 + q.alpha_r * x, 2.0 / 3.0));
  const double softening = 2.0 * q.p * q.gamma_K * (1.0 - q.beta_K) / (q.K0 - 2.0 * q.p) * e / (d * d);
  return swelling - softening;
}

// eq. 8
double Model1d::deps_dx0() const {
  const auto& q = params_;
  return (q.alpha_r * q.K0 + 6.0 * q.gamma_K * (q.beta_K - 1.0) * q.p) / (3.0 * (q.K0 - 2.0 * q.p));
}

// eq. 5 with r(x) from eq. 1, K(x) from eq. 2 and u(x) from eq. 4.
double Model1d::eps_n_from_definition(double x, double r0) const {
  const auto& q = params_;
  const SwellingLaw swelling(q.alpha_r);
  const SofteningLaw softening(q.K0, q.beta_K, q.gamma_K);
  const double u = 2.0 * r0 * q.p / softening.stiffness(x);    // eq. 4
  const double u0 = 2.0 * r0 * q.p / softening.stiffness(0.0);  // eq. 4 at x = 0
  return ((swelling.radius(r0, x) - u) - (r0 - u0)) / (r0 - u0);  // eq. 5
}

// eq. 9
double Model1d::p_hat(double K0, double beta_K, double gamma_K, double alpha_r) {
  return alpha_r * K0 / (6.0 * (1.0 - beta_K) * gamma_K);
}

namespace {
// Root of deps_dx between a and b (sign change assumed), by bisection to
// machine precision: 60 halvings of an interval of at most x_max.
double bisect_slope(const Model1d& m, double a, double b) {
  double fa = m.deps_dx(a);
  for (int i = 0; i < 60; ++i) {
    const double c = 0.5 * (a + b);
    const double fc = m.deps_dx(c);
    if ((fc > 0.0) == (fa > 0.0)) {
      a = c;
      fa = fc;
    } else {
      b = c;
    }
  }
  return 0.5 * (a + b);
}
}  // namespace

Model1dSummary Model1d::analyse(double x_max) const {
  check_x(x_max);
  Model1dSummary s{};
  const auto& q = params_;
  s.p_hat = (q.gamma_K > 0.0 && q.beta_K < 1.0) ? p_hat(q.K0, q.beta_K, q.gamma_K, q.alpha_r)
                                                 : std::numeric_limits<double>::infinity();
  s.deps_dx0 = deps_dx0();
  s.final_eps = eps_n(x_max);
  s.redilation_x = -1.0;
  s.peak_x = 0.0;
  s.peak_eps = 0.0;

  // The slope of eq. 7 is a decreasing swelling rate minus a unimodal softening
  // rate, so it changes sign at most twice on [0, x_max]; a fine scan with
  // bisection finds every change.
  constexpr int kScan = 1024;
  double x_prev = 0.0, f_prev = s.deps_dx0;
  bool found_peak = false;
  for (int i = 1; i <= kScan && x_max > 0.0; ++i) {
    const double x = x_max * i / kScan;
    const double f = deps_dx(x);
    if (f_prev > 0.0 && f <= 0.0 && !found_peak) {
      s.peak_x = bisect_slope(*this, x_prev, x);
      found_peak = true;
    } else if (f_prev <= 0.0 && f > 0.0 && s.redilation_x < 0.0) {
      s.redilation_x = bisect_slope(*this, x_prev, x);
    }
    x_prev = x;
    f_prev = f;
  }
  if (s.deps_dx0 <= 0.0) {
    s.regime = Regime::compaction;
    s.peak_x = 0.0;
  } else if (found_peak) {
    s.regime = Regime::dilation_compaction;
  } else {
    s.regime = Regime::dilation;
    s.peak_x = x_max;
  }
  s.peak_eps = eps_n(s.peak_x);
  return s;
}

std::vector<Model1dPoint> Model1d::curve(double x_max, int n_points) const {
  check_x(x_max);
  if (n_points < 2) throw InputError(fmt::format("a curve needs at least 2 points, got {}", n_points));
  std::vector<Model1dPoint> out;
  out.reserve(static_cast<std::size_t>(n_points));
  for (int i = 0; i < n_points; ++i) {
    const double x = x_max * i / (n_points - 1);
    out.push_back({x, eps_n(x), eps_swelling(x), eps_softening(x), deps_dx(x)});
  }
  return out;
}

namespace {
double log_axis(double lo, double hi, int i, int n) {
  if (n == 1) return lo;
  return lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
}
}  // namespace

std::vector<RegimeMapCell> regime_map(const RegimeMapSpec& spec) {
  if (spec.n_p < 1 || spec.n_gamma < 1)
    throw InputError(fmt::format("regime map needs at least one cell per axis, got {} x {}", spec.n_p, spec.n_gamma));
  if (!(spec.p_over_K0_min > 0.0 && spec.p_over_K0_max >= spec.p_over_K0_min && spec.p_over_K0_max < 0.5))
    throw InputError(fmt::format("p/K0 range [{}, {}] must satisfy 0 < min <= max < 0.5 (K0 > 2p)",
                                 spec.p_over_K0_min, spec.p_over_K0_max));
  if (!(spec.gamma_min > 0.0 && spec.gamma_max >= spec.gamma_min))
    throw InputError(fmt::format("gamma_K range [{}, {}] must satisfy 0 < min <= max (log axis)",
                                 spec.gamma_min, spec.gamma_max));
  std::vector<RegimeMapCell> cells;
  cells.reserve(static_cast<std::size_t>(spec.n_p) * spec.n_gamma);
  for (int ig = 0; ig < spec.n_gamma; ++ig) {
    const double gamma = log_axis(spec.gamma_min, spec.gamma_max, ig, spec.n_gamma);
    for (int ip = 0; ip < spec.n_p; ++ip) {
      const double p = log_axis(spec.p_over_K0_min, spec.p_over_K0_max, ip, spec.n_p);
      const Model1d m({1.0, spec.beta_K, gamma, spec.alpha_r, p});
      cells.push_back({p, gamma, m.analyse(spec.x_max)});
    }
  }
  return cells;
}

}  // namespace swelldem
