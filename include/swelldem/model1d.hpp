// model1d.hpp — the analytical two-particle model of the paper (eqs. 4–9).
//
// Two identical particles stacked in a cell of width 2 r0 under a vertical
// stress p, with a linear contact K(x) u = 2 r0 p whose stiffness softens like
// eq. 2. Everything follows in closed form: the relative height change
// eps_n(x) (eq. 6) split into its swelling and softening parts, its slope
// (eqs. 7, 8) and the critical stress p_hat (eq. 9). On top of the paper we
// classify the response into regimes and sample regime maps over (p/K0, γ_K):
// a cheap exploration tool. Only the ratio p/K0 matters; r0 drops out.
#pragma once

#include <string>
#include <vector>

namespace swelldem {

struct Model1dParams {
  double K0 = 1.0;        // stiffness of the 1D system at x = 0
  double beta_K = 0.01;   // K(inf)/K0, in (0, 1]
  double gamma_K = 12.0;  // softening rate, >= 0
  double alpha_r = 1.0;   // swelling coefficient of eq. 1
  double p = 0.0;         // vertical stress (same force/length unit as K0 u / (2 r0))
};

enum class Regime { dilation, dilation_compaction, compaction };
std::string to_string(Regime regime);  // "dilation", "dilation-compaction", "compaction"

struct Model1dPoint {
  double x, eps_n, eps_swelling, eps_softening, deps_dx;
};

struct Model1dSummary {
  double p_hat;       // eq. 9
  double deps_dx0;    // eq. 8
  double peak_x;      // x of the first maximum of eps_n on [0, x_max]
  double peak_eps;    // eps_n there
  double final_eps;   // eps_n(x_max)
  Regime regime;
  // Late re-dilation: once softening is nearly complete the swelling term wins
  // again, so eps_n can rise after a minimum. The x of that minimum, or -1.
  double redilation_x;
};

class Model1d {
 public:
  // Validates: K0 > 0, beta_K in (0, 1], gamma_K >= 0, alpha_r >= 0, p >= 0,
  // and K0 > 2p (else eqs. 6–8 change sign or divide by zero).
  explicit Model1d(const Model1dParams& params);

  const Model1dParams& params() const { return params_; }

  double eps_swelling(double x) const;   // first term of eq. 6
  double eps_softening(double x) const;  // second term of eq. 6 (subtracted)
  double eps_n(double x) const;          // eq. 6
  double deps_dx(double x) const;        // eq. 7
  double deps_dx0() const;               // eq. 8
  // eq. 5 evaluated from eqs. 1, 2 and 4 for a particle of radius r0, without
  // the algebra of eq. 6: the reference the closed form is tested against.
  double eps_n_from_definition(double x, double r0) const;

  Model1dSummary analyse(double x_max) const;
  std::vector<Model1dPoint> curve(double x_max, int n_points) const;

  static double p_hat(double K0, double beta_K, double gamma_K, double alpha_r);  // eq. 9

 private:
  Model1dParams params_;
};

struct RegimeMapSpec {
  double beta_K = 0.01, alpha_r = 1.0, x_max = 0.5;
  double p_over_K0_min = 1e-4, p_over_K0_max = 0.1;  // log-spaced axis
  double gamma_min = 0.5, gamma_max = 50.0;          // log-spaced axis
  int n_p = 80, n_gamma = 80;
};

struct RegimeMapCell {
  double p_over_K0, gamma_K;
  Model1dSummary summary;
};

// Row-major over (gamma, p): cell(i_gamma, i_p) = cells[i_gamma * n_p + i_p].
std::vector<RegimeMapCell> regime_map(const RegimeMapSpec& spec);

}  // namespace swelldem
