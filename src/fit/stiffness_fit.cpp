#include "swelldem/fit/stiffness_fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include <Eigen/Core>
#include <fmt/format.h>
#include <glog/logging.h>

#include "swelldem/fit/beta_choice.hpp"
#include "swelldem/fit/covariance.hpp"
#include "swelldem/fit/fit_state.hpp"
#include "swelldem/fit/lack_of_fit.hpp"
#include "swelldem/fit/solve.hpp"
#include "swelldem/fit/test_flags.hpp"

namespace swelldem::fit {
namespace {

// Ceres reports through glog; swelldem reports its own errors, so a normal run
// prints nothing on stderr. Only FATAL messages (a Ceres bug) get through.
void quiet_ceres() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("swelldem");
    FLAGS_minloglevel = google::GLOG_FATAL;
    FLAGS_logtostderr = false;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
  });
}

}  // namespace

namespace detail {

// The whole fit for the free and fixed parameters the options give.
FitResult fit_model(const CompressionData& data, const FitOptions& options) {
  check_options(data, options);
  FitResult res;
  res.options = options;
  res.n_tests = data.tests.size();
  res.n_groups = data.groups.size();

  FitState f(data, options);
  select_tests(f, res);
  f.s = make_setup(f.groups, options);
  res.n_free = static_cast<std::size_t>(std::count(f.s.free.begin(), f.s.free.end(), true));
  check_determined(f, res.n_free);
  check_group_sizes(f);
  group_scales(f);

  build_two_stage_problem(f);
  multistart(f, res.solver);
  f.z.assign(data.tests.size(), 0.0);
  f.tau.assign(f.groups.size(), 0.0);
  if (options.mode == FitMode::global) fit_global(f, res);

  check_bounds(f);
  robust_test_weights(f);
  covariance_scale(f, res);
  fill_estimates(f, res, compute_covariance(f, res));
  check_identifiability(f, res);

  group_results(f, res);
  lack_of_fit(f, res);
  test_results(f, res);
  if (res.n_brittle > 0 && options.brittle == Brittle::include)
    res.warnings.push_back(fmt::format("{} brittle test{} (window R2 < {:g}) {} in the group means (a break inside the "
                                       "window lowers a test's stiffness); --brittle exclude leaves them out",
                                       res.n_brittle, res.n_brittle == 1 ? "" : "s", options.min_r2,
                                       res.n_brittle == 1 ? "is" : "are"));
  res.solver.converged = true;
  return res;
}

}  // namespace detail

double FitResult::stiffness(double x) const {
  return k0() * (beta_k() + (1.0 - beta_k()) * std::exp(-gamma_k() * x));  // eq. 2
}

double FitResult::stiffness_se(double x) const {
  const double e = std::exp(-gamma_k() * x);
  Eigen::Vector3d g(beta_k() + (1.0 - beta_k()) * e, k0() * (1.0 - e), -k0() * (1.0 - beta_k()) * x * e);
  const double v = g.dot(covariance * g);
  return v > 0 ? std::sqrt(v) : 0.0;
}

FitResult fit_stiffness(const CompressionData& data, const FitOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  quiet_ceres();
  check_options(data, options);
  FitResult res =
      options.choose_beta && options.fixed.beta_k ? detail::fit_choosing_beta(data, options)
                                              : detail::fit_as_given(data, options);
  res.solver.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace swelldem::fit
