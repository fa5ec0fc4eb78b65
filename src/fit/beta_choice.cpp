#include "swelldem/fit/beta_choice.hpp"

#include <algorithm>
#include <optional>
#include <string>

#include <boost/math/distributions/fisher_f.hpp>
#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/fit/fit_state.hpp"

namespace swelldem::fit::detail {
namespace {

// The fit with beta_k free, when it passes every check a fit must pass
// (converged off the bounds, full-rank covariance, 95 % intervals of beta_k
// and gamma_k inside their ranges, no correlation beyond 0.999) and leaves a
// degree of freedom; otherwise none, and why not. An error of the free fit that
// does not depend on beta_k comes again from the fixed one.
std::optional<FitResult> fit_beta_free(const CompressionData& data, const FitOptions& options, std::string& why_not) {
  FitOptions free_beta = options;
  free_beta.fixed.beta_k.reset();
  try {
    FitResult r = fit_model(data, free_beta);
    if (r.lack_of_fit.tested && r.covariance_scaled) return r;
    why_not = fmt::format("with beta_k free no degree of freedom is left ({} water contents with 2 or more tests, "
                          "{} free parameters)",
                          r.lack_of_fit.dof + static_cast<double>(r.n_free), r.n_free);
  } catch (const Refusal& e) {
    why_not = "with beta_k free, " + e.problem();
  } catch (const NumericalError& e) {
    why_not = std::string("with beta_k free, ") + e.what();
  } catch (const InputError& e) {
    why_not = std::string("with beta_k free, ") + e.what();
  }
  return std::nullopt;
}

// Extra-sum-of-squares F test of beta_k fixed (nested) against free, on the
// group-level χ² of each fit (the q that scales its covariance):
// F = (Q_fixed − Q_free) / (Q_free / dof_free) against F(1, dof_free).
double nested_p_value(const FitResult& fixed, const FitResult& free) {
  const double q_free = free.reduced_chi2 * free.dof, q_fixed = fixed.reduced_chi2 * fixed.dof;
  const double scale = q_free / free.dof;
  if (!(scale > 0)) return q_fixed > q_free ? 0.0 : 1.0;  // exact data
  const double f = std::max(0.0, (q_fixed - q_free) / scale);
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(1.0, free.dof), f));
}

}  // namespace

FitResult fit_as_given(const CompressionData& data, const FitOptions& options) {
  FitResult r = fit_model(data, options);
  r.beta_choice.by_data = false;
  r.beta_choice.free = !options.fixed.beta_k.has_value();
  r.beta_choice.reason = r.beta_choice.free ? "free, as asked"
                                            : fmt::format("fixed at {:g}, as asked{}", *options.fixed.beta_k,
                                                          *options.fixed.beta_k == 0.01 ? " (the paper's Table 1)" : "");
  return r;
}

// The model chosen by the data: beta_k is fitted when the fit with it free
// passes every check and the F test rejects beta_k at its fixed value (level
// options.beta_level); otherwise it stays fixed. Deciding by a test of the
// value, not by the width of its interval, keeps beta_k fixed on narrow data
// where a tight-looking interval would be a chance event.
FitResult fit_choosing_beta(const CompressionData& data, const FitOptions& options) {
  const double v = *options.fixed.beta_k;
  const std::string fixed_at = fmt::format("fixed at {:g}{}", v, v == 0.01 ? " (the paper's Table 1)" : "");
  std::string why_not;
  std::optional<FitResult> free = fit_beta_free(data, options, why_not);
  if (!free) {
    FitResult r = fit_model(data, options);
    r.beta_choice = {true, false, fixed_at + ": the data do not identify it (" + why_not + ")"};
    return r;
  }
  const ParameterEstimate& b = free->parameters.beta_k;
  FitResult fixed;
  try {
    fixed = fit_model(data, options);
  } catch (const NumericalError& e) {
    free->beta_choice = {true, true,
                         fmt::format("free: the data identify it (95 % interval [{:.3g}, {:.3g}]) and with beta_k {} "
                                     "the fit is refused ({})",
                                     b.ci_low, b.ci_high, fixed_at, e.what())};
    return *free;
  }
  const double p = nested_p_value(fixed, *free);
  if (p < options.beta_level) {
    free->beta_choice = {true, true,
                         fmt::format("free: the data identify it (95 % interval [{:.3g}, {:.3g}]) and reject "
                                     "beta_k = {:g} (F test of the group means, p = {:.2g} < {:g})",
                                     b.ci_low, b.ci_high, v, p, options.beta_level),
                         p};
    return *free;
  }
  fixed.beta_choice = {true, false,
                       fmt::format("{}: the data do not reject it (F test of beta_k free against fixed, p = {:.2g} "
                                   ">= {:g})",
                                   fixed_at, p, options.beta_level),
                       p};
  return fixed;
}

}  // namespace swelldem::fit::detail
