#include "swelldem/fit/covariance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/SVD>
#include <boost/math/distributions/students_t.hpp>
#include <ceres/ceres.h>
#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/fit/residuals.hpp"

namespace swelldem::fit::detail {
namespace {

// The parameter at position i of the solver's vectors.
Parameter parameter_at(int i) { return kParameters[static_cast<std::size_t>(i)]; }

std::string join_names(const std::vector<int>& idx) {
  std::string s;
  for (std::size_t i = 0; i < idx.size(); ++i) {
    if (i > 0) s += i + 1 == idx.size() ? " and " : ", ";
    s += parameter_name(parameter_at(idx[i]));
  }
  return s;
}

// Names the parameters along the weakest direction of the scaled Jacobian,
// for the message of a rank-deficient problem.
std::vector<int> weak_direction(ceres::Problem& problem, std::array<double, 3>& p, const std::array<bool, 3>& free) {
  ceres::Problem::EvaluateOptions eo;
  std::vector<int> cols;
  for (int i = 0; i < 3; ++i)
    if (free[static_cast<std::size_t>(i)]) {
      eo.parameter_blocks.push_back(&p[static_cast<std::size_t>(i)]);
      cols.push_back(i);
    }
  ceres::CRSMatrix jac;
  if (!problem.Evaluate(eo, nullptr, nullptr, nullptr, &jac) || cols.empty()) return cols;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(jac.num_rows, jac.num_cols);
  for (int r = 0; r < jac.num_rows; ++r)
    for (int k = jac.rows[static_cast<std::size_t>(r)]; k < jac.rows[static_cast<std::size_t>(r) + 1]; ++k)
      J(r, jac.cols[static_cast<std::size_t>(k)]) = jac.values[static_cast<std::size_t>(k)];
  // column-normalise so the direction is scale free
  for (int c = 0; c < J.cols(); ++c) {
    const double nrm = J.col(c).norm();
    if (nrm > 0) J.col(c) /= nrm;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::VectorXd v = svd.matrixV().col(svd.matrixV().cols() - 1);
  std::vector<int> involved;
  for (int c = 0; c < v.size(); ++c)
    if (std::abs(v(c)) > 0.2) involved.push_back(cols[static_cast<std::size_t>(c)]);
  return involved;
}

std::string fix_advice(double x_max) {
  return fmt::format(
      "the water contents reach only x = {:.3g}; fix one parameter (e.g. --fix beta_k=0.01 as the paper's Table 1) "
      "or add tests at higher water content",
      x_max);
}

// Why a fit ended on a bound, as advice.
std::string bound_reason(const FitState& f) {
  const auto& p = f.p;
  const double x_lo = f.groups.front().x, x_hi = f.groups.back().x;
  // How much the fitted curve falls over the water contents given.
  const double drop = 1.0 - eq2(p[0], p[1], p[2], x_hi) / eq2(p[0], p[1], p[2], x_lo);
  if (drop < 0.05)
    return fmt::format("the data show almost no softening (the fitted k falls by {:.2g} % between x = {:.3g} and "
                       "{:.3g}), so beta_k and gamma_k are not determined: fit a constant k0 with --fix beta_k=1 "
                       "--fix gamma_k=0, or add tests at higher water content",
                       100.0 * drop, x_lo, x_hi);
  if (f.s.free[1] && p[1] >= 1.0 - 1e-9)
    return "beta_k = 1 means no softening, so gamma_k has no effect: the data show no significant decrease of k; "
           "fit a constant k0 with --fix beta_k=1 --fix gamma_k=0, or fix beta_k below 1";
  if (f.s.free[2] && p[2] <= 1e-9)
    return "gamma_k = 0 means no softening, so beta_k has no effect: fix gamma_k or beta_k";
  if (f.s.free[1] && p[1] <= 1e-9)
    return "beta_k and gamma_k cannot both be identified from these data: " + fix_advice(x_hi);
  return "k0 is not determined by these data";
}

// q = Σ_g (mean_g − k(x_g))² / var(mean_g), with var(mean_g) from τ_g and σ
// (global), the robust scatter (robust), or the SE of the mean; with a loss
// the mean and its variance are robust-weighted.
double group_chi2(const FitState& f, double sigma_noise) {
  const auto& data = f.data;
  const auto& p = f.p;
  double q = 0;
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    double sw = 0, swk = 0;
    for (std::size_t i : G.tests) {
      sw += f.test_weight[i];
      swk += f.test_weight[i] * data.tests[i].stiffness;
    }
    double per_test_var = 0;
    if (f.gproblem) {
      double noise_var = 0;
      for (std::size_t i : G.tests)
        noise_var +=
            sigma_noise * sigma_noise / (data.tests[i].sum_dd * data.tests[i].diameter * data.tests[i].diameter);
      per_test_var = f.tau[g] * f.tau[g] + noise_var / static_cast<double>(G.count);
    } else {
      per_test_var = f.robust ? f.scale_si[g] * f.scale_si[g]
                              : f.scale_si[g] * f.scale_si[g] * static_cast<double>(G.count);
    }
    const double group_var = per_test_var / std::max(sw, 1e-12);
    const double r = (swk / std::max(sw, 1e-12) - eq2(p[0], p[1], p[2], G.x) * f.k_scale());
    q += r * r / group_var;
  }
  return q;
}

// Why ceres::Covariance found the problem rank deficient, as advice.
std::string rank_deficiency_reason(FitState& f) {
  const std::vector<int> weak = weak_direction(f.fitted(), f.p, f.s.free);
  if (weak == std::vector<int>{2} && !f.s.free[1] && f.s.fixed_value[1] >= 1.0)
    return "with beta_k = 1 the stiffness does not depend on gamma_k: also fix gamma_k=0 to fit a constant k0";
  if (weak == std::vector<int>{1} && !f.s.free[2] && f.s.fixed_value[2] == 0.0)
    return "with gamma_k = 0 the stiffness does not depend on beta_k: also fix beta_k=1 to fit a constant k0";
  if (weak.size() == 1)
    return fmt::format("the fit does not change with {}; fix it", parameter_name(parameter_at(weak[0])));
  return fmt::format("{} cannot be identified together: {}", join_names(weak), fix_advice(f.x_max()));
}

}  // namespace

// An estimate on its bound has no interval and means the data do not
// determine it (or the model degenerates): an error.
void check_bounds(const FitState& f) {
  const auto& p = f.p;
  const auto& free = f.s.free;
  std::vector<int> at;
  if (free[0] && p[0] <= 1e-9) at.push_back(0);
  if (free[1] && (p[1] <= 1e-9 || p[1] >= 1.0 - 1e-9)) at.push_back(1);
  if (free[2] && p[2] <= 1e-9) at.push_back(2);
  if (at.empty()) return;
  std::string what;
  for (int i : at) {
    if (!what.empty()) what += "; ";
    const double v = i == 0 ? p[0] * f.k_scale() : p[static_cast<std::size_t>(i)];
    what += fmt::format("{} = {:.6g}", parameter_name(parameter_at(i)), v);
  }
  throw Refusal(fmt::format("the fit ended on the bound of {} ({})", join_names(at), what), bound_reason(f));
}

// Scale of the covariance. Uniform weights: the reduced χ² of the fit.
// Weights 1/SE² (and τ_g, σ): these are estimated from ~10 tests per group,
// and intervals from them alone are too short (coverage 89 % on the shipped
// design); so the covariance is scaled by the group-level reduced χ²,
// q = Σ_g (mean_g − k(x_g))² / var(mean_g) / (G − p), and intervals use
// Student t with G − p degrees of freedom (Knapp–Hartung). For two-stage
// without a loss q is the fit's own reduced χ². With G = p no scale can be
// estimated and the weights are used as they are (z intervals).
void covariance_scale(const FitState& f, FitResult& res) {
  const auto& data = f.data;
  const std::size_t n_used = data.tests.size() - res.n_excluded;
  res.n_residuals = f.gproblem ? res.n_points + n_used : (f.robust ? n_used : f.groups.size());
  res.chi2 = 2.0 * res.solver.final_cost;
  if (f.uniform && !f.gproblem) {
    res.dof = static_cast<double>(res.n_residuals) - static_cast<double>(res.n_free);
    if (!(res.dof >= 1))
      throw NumericalError(fmt::format("uniform weights: {} residuals and {} free parameters leave no degree of "
                                       "freedom to estimate the scatter; use --weights se or fix a parameter",
                                       res.n_residuals, res.n_free));
    res.reduced_chi2 = res.chi2 / res.dof;
    res.covariance_scaled = true;
    return;
  }
  res.dof = static_cast<double>(f.groups.size()) - static_cast<double>(res.n_free);
  const double q = group_chi2(f, res.sigma_noise);
  if (res.dof >= 1) {
    res.reduced_chi2 = q / res.dof;
    res.covariance_scaled = true;
  } else {
    res.reduced_chi2 = std::numeric_limits<double>::quiet_NaN();
    res.covariance_scaled = false;
  }
}

// The covariance of (k0, beta_k, gamma_k) in SI from ceres::Covariance,
// scaled by the reduced χ² when covariance_scale() says so; zero for fixed.
Eigen::Matrix3d compute_covariance(FitState& f, const FitResult& res) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  if (!f.options.covariance) return cov;
  auto& p = f.p;
  ceres::Covariance::Options co;
  co.algorithm_type = f.gproblem ? ceres::SPARSE_QR : ceres::DENSE_SVD;
  co.num_threads = 1;
  co.apply_loss_function = true;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i; j < 3; ++j)
      if (f.s.free[i] && f.s.free[j]) blocks.emplace_back(&p[i], &p[j]);
  if (!covariance.Compute(blocks, &f.fitted()))
    throw Refusal("the covariance of the fit is rank deficient", rank_deficiency_reason(f));
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i; j < 3; ++j) {
      if (!(f.s.free[i] && f.s.free[j])) continue;
      double v = 0;
      covariance.GetCovarianceBlock(&p[i], &p[j], &v);
      const double si = i == 0 ? f.k_scale() : 1.0, sj = j == 0 ? f.k_scale() : 1.0;
      cov(static_cast<int>(i), static_cast<int>(j)) = cov(static_cast<int>(j), static_cast<int>(i)) = v * si * sj;
    }
  if (res.covariance_scaled) cov *= res.reduced_chi2;
  return cov;
}

// Values, standard errors, 95 % intervals (value ± t(dof)·se) and correlation.
void fill_estimates(const FitState& f, FitResult& res, const Eigen::Matrix3d& cov) {
  res.covariance = cov;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double d = std::sqrt(cov(i, i) * cov(j, j));
      res.correlation(i, j) = i == j ? 1.0 : (d > 0 ? cov(i, j) / d : 0.0);
    }
  const double critical = res.covariance_scaled ? student_t95(res.dof) : kZ95;
  for (Parameter p : kParameters) {
    const int i = index(p);
    auto& e = res.parameters[p];
    e.value = p == Parameter::k0 ? f.p[0] * f.k_scale() : f.p[static_cast<std::size_t>(i)];
    e.fixed = !f.s.free[static_cast<std::size_t>(i)];
    e.se = e.fixed ? 0.0
                   : (f.options.covariance ? std::sqrt(std::max(0.0, cov(i, i)))
                                           : std::numeric_limits<double>::quiet_NaN());
    e.dof = e.fixed || !res.covariance_scaled ? std::numeric_limits<double>::infinity() : res.dof;
    e.critical = e.fixed ? 0.0 : critical;
    e.ci_low = e.value - e.critical * e.se;
    e.ci_high = e.value + e.critical * e.se;
  }
}

// Practical identifiability: an interval of beta_k or gamma_k that leaves
// the admissible range, or a near-perfect correlation, means the data
// cannot separate the parameters: an error. An interval of k0 reaching 0
// alone only says k0 is imprecise (large scatter): a warning.
void check_identifiability(const FitState& f, FitResult& res) {
  if (!f.options.covariance) return;
  std::vector<int> bad;
  bool k0_out = false;
  for (Parameter p : kParameters) {
    const auto& e = res.parameters[p];
    if (e.fixed) continue;
    const bool out = p == Parameter::k0       ? e.ci_low <= 0
                     : p == Parameter::beta_k ? (e.ci_low <= 0 || e.ci_high > 1)
                                              : e.ci_low < 0;
    if (out && p == Parameter::k0) k0_out = true;
    if (out && p != Parameter::k0) bad.push_back(index(p));
  }
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (std::abs(res.correlation(i, j)) > 0.999) {
        if (std::find(bad.begin(), bad.end(), i) == bad.end()) bad.push_back(i);
        if (std::find(bad.begin(), bad.end(), j) == bad.end()) bad.push_back(j);
      }
  if (!bad.empty() && k0_out && std::find(bad.begin(), bad.end(), 0) == bad.end()) bad.push_back(0);
  std::sort(bad.begin(), bad.end());
  if (!bad.empty()) {
    std::string detail;
    for (int i : bad) {
      const auto& e = res.parameters[parameter_at(i)];
      detail += fmt::format("{}{} = {:.4g}, 95 % interval [{:.4g}, {:.4g}]", detail.empty() ? "" : "; ",
                            parameter_name(parameter_at(i)), e.value, e.ci_low, e.ci_high);
    }
    const std::string advice =
        f.s.free[1] ? fix_advice(f.x_max())
                    : "the scatter of the tests is too large to resolve the softening: add tests per water content "
                      "or water contents";
    throw Refusal(fmt::format("{} cannot {}be identified from these data ({})", join_names(bad),
                              bad.size() > 1 ? "all " : "", detail),
                  advice);
  }
  if (k0_out)
    res.warnings.push_back(fmt::format("k0 is poorly determined: its 95 % interval [{:.4g}, {:.4g}] reaches 0",
                                       res.parameters.k0.ci_low, res.parameters.k0.ci_high));
}

}  // namespace swelldem::fit::detail

namespace swelldem::fit {

double student_t95(double dof) {
  if (!(dof >= 1.0)) throw InputError(fmt::format("Student t needs at least 1 degree of freedom (got {})", dof));
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), 0.975);
}

}  // namespace swelldem::fit
