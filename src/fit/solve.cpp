#include "swelldem/fit/solve.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/fit/residuals.hpp"
#include "swelldem/fit/starts.hpp"

namespace swelldem::fit::detail {
namespace {

std::unique_ptr<ceres::LossFunction> make_loss(Loss loss, double scale) {
  switch (loss) {
    case Loss::none: return nullptr;
    case Loss::huber: return std::make_unique<ceres::HuberLoss>(scale > 0 ? scale : 1.345);
    case Loss::cauchy: return std::make_unique<ceres::CauchyLoss>(scale > 0 ? scale : 2.385);
  }
  return nullptr;
}

ceres::Solver::Options solver_options(bool schur, int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = schur ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.num_threads = 1;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  return o;
}

void set_bounds(ceres::Problem& problem, std::array<double, 3>& p, const std::array<bool, 3>& free) {
  for (int i = 0; i < 3; ++i) {
    if (!free[static_cast<std::size_t>(i)]) {
      problem.SetParameterBlockConstant(&p[static_cast<std::size_t>(i)]);
      continue;
    }
    problem.SetParameterLowerBound(&p[static_cast<std::size_t>(i)], 0, 0.0);  // k0 > 0, β > 0, γ ≥ 0
    if (i == 1) problem.SetParameterUpperBound(&p[1], 0, 1.0);                 // β ≤ 1
  }
}

bool solver_converged(const ceres::Solver::Summary& s) {
  return s.termination_type == ceres::CONVERGENCE && std::isfinite(s.final_cost);
}

struct Solved {
  std::array<double, 3> p{};
  ceres::Solver::Summary summary;
  int tried = 0, converged = 0;
};

ceres::Problem::Options problem_options() {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = false;
  return po;
}

void record_solve(SolverReport& r, const ceres::Solver::Summary& sum, ceres::LinearSolverType solver) {
  r.initial_cost = sum.initial_cost;
  r.final_cost = sum.final_cost;
  r.termination = ceres::TerminationTypeToString(sum.termination_type);
  r.message = sum.message;
  r.linear_solver = ceres::LinearSolverTypeToString(solver);
}

// Global mode: the measurement noise σ from the per-test lines. The median
// test's residual sd, not the pooled one: a few brittle tests (residuals of a
// whole force drop) would otherwise set σ for everyone.
double measurement_noise(const FitState& f) {
  const auto& data = f.data;
  std::vector<double> per_test;
  double f_rms = 0;
  std::size_t nf = 0;
  for (std::size_t i = 0; i < data.tests.size(); ++i) {
    if (!f.used(i)) continue;
    const auto& t = data.tests[i];
    per_test.push_back(std::sqrt(t.residual_ss / (static_cast<double>(t.n_window) - 1.0)));
    for (std::size_t j = 0; j < t.force.size(); ++j)
      if (in_window(t.displacement[j], data.window)) {
        f_rms += t.force[j] * t.force[j];
        ++nf;
      }
  }
  f_rms = std::sqrt(f_rms / static_cast<double>(std::max<std::size_t>(nf, 1)));
  std::sort(per_test.begin(), per_test.end());
  double sigma = per_test[per_test.size() / 2];
  return std::max(sigma, kRelFloor * f_rms);
}

// τ_g: the group's scatter of k_i net of what the measurement noise adds,
// var(k_i) ≈ σ²/(Σδ² (2r)²).
void random_effect_scales(FitState& f, double sigma) {
  const auto& data = f.data;
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    double noise_var = 0;
    for (std::size_t i : G.tests) {
      const auto& t = data.tests[i];
      noise_var += sigma * sigma / (t.sum_dd * t.diameter * t.diameter);
    }
    noise_var /= static_cast<double>(G.count);
    const double spread = f.robust ? f.robust_sd[g] : G.sd;
    const double floor = kRelFloor * std::max(std::abs(G.mean), 1e-3 * f.k_scale());
    f.tau[g] = std::sqrt(std::max(spread * spread - noise_var, floor * floor));
  }
}

// Every window point of every test, with one random effect per test started
// at the test's own deviation from the two-stage curve.
void build_global_problem(FitState& f, double sigma) {
  const auto& data = f.data;
  const double k_scale = f.k_scale();
  auto& p = f.p;
  f.gproblem = std::make_unique<ceres::Problem>(problem_options());
  const double inv_sigma = 1.0 / sigma;
  for (std::size_t i = 0; i < data.tests.size(); ++i) {
    if (!f.used(i)) continue;
    const auto& t = data.tests[i];
    const double tg = f.tau[f.group_of[i]] / k_scale;
    f.z[i] = (t.stiffness / k_scale - eq2(p[0], p[1], p[2], t.x)) / tg;
    if (!f.robust) {
      auto* fn = new TestPointsResidual{t.x, inv_sigma, tg, {}, {}};
      for (std::size_t j = 0; j < t.force.size(); ++j)
        if (in_window(t.displacement[j], data.window)) {
          fn->c.push_back(k_scale * t.diameter * t.displacement[j]);
          fn->f.push_back(t.force[j]);
        }
      const int n = static_cast<int>(fn->c.size());
      f.gproblem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<TestPointsResidual, ceres::DYNAMIC, 1, 1, 1, 1>(fn, n), nullptr, &p[0],
          &p[1], &p[2], &f.z[i]);
    } else {
      // a robust loss acts on each point (the points after a brittle break)
      for (std::size_t j = 0; j < t.force.size(); ++j) {
        const double d = t.displacement[j];
        if (!in_window(d, data.window)) continue;
        f.gproblem->AddResidualBlock(new ceres::AutoDiffCostFunction<PointResidual, 1, 1, 1, 1, 1>(
                                         new PointResidual{t.x, k_scale * t.diameter * d, t.force[j], inv_sigma, tg}),
                                     f.loss.get(), &p[0], &p[1], &p[2], &f.z[i]);
      }
    }
    f.gproblem->AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(new PriorResidual),
                                 f.loss.get(), &f.z[i]);
  }
  set_bounds(*f.gproblem, p, f.s.free);
}

}  // namespace

double robust_weight(const ceres::LossFunction* loss, double r) {
  if (loss == nullptr) return 1.0;
  double rho[3];
  loss->Evaluate(r * r, rho);
  return rho[1];
}

// Stage 2 of the paper: eq. 2 against the group means, or against the single
// tests with a robust loss.
void build_two_stage_problem(FitState& f) {
  const double k_scale = f.k_scale();
  auto& p = f.p;
  f.loss = make_loss(f.options.loss, f.options.loss_scale);
  f.problem = std::make_unique<ceres::Problem>(problem_options());
  if (!f.robust) {
    for (std::size_t g = 0; g < f.s.gx.size(); ++g)
      f.problem->AddResidualBlock(new ceres::AutoDiffCostFunction<MeanResidual, 1, 1, 1, 1>(
                                      new MeanResidual{f.s.gx[g], f.s.gy[g], k_scale / f.scale_si[g]}),
                                  nullptr, &p[0], &p[1], &p[2]);
  } else {
    for (std::size_t i = 0; i < f.data.tests.size(); ++i) {
      if (!f.used(i)) continue;
      const auto& t = f.data.tests[i];
      f.problem->AddResidualBlock(new ceres::AutoDiffCostFunction<MeanResidual, 1, 1, 1, 1>(new MeanResidual{
                                      t.x, t.stiffness / k_scale, k_scale / f.scale_si[f.group_of[i]]}),
                                  f.loss.get(), &p[0], &p[1], &p[2]);
    }
  }
  set_bounds(*f.problem, p, f.s.free);
}

// Solves the two-stage problem from every starting point; the converged start
// of least cost wins and is left in f.p.
void multistart(FitState& f, SolverReport& report) {
  const std::vector<Start> starts = starting_points(f.s, f.options.starts);
  const ceres::Solver::Options so = solver_options(false, f.options.max_iterations);
  auto& p = f.p;
  Solved best;
  bool have = false;
  ceres::Solver::Summary last;
  for (const auto& st : starts) {
    for (std::size_t i = 0; i < 3; ++i) p[i] = f.s.free[i] ? st.p[i] : f.s.fixed_value[i];
    ceres::Solver::Summary sum;
    ceres::Solve(so, f.problem.get(), &sum);
    ++best.tried;
    last = sum;
    if (!solver_converged(sum)) continue;
    ++best.converged;
    if (!have || sum.final_cost < best.summary.final_cost) {
      best.p = p;
      best.summary = sum;
      have = true;
    }
  }
  if (!have)
    throw NumericalError(fmt::format("the fit of eq. 2 did not converge from any of {} starting points (last: {}); "
                                     "check the data (plot them with --out), fix a parameter or allow more "
                                     "iterations (--max-iterations, now {})",
                                     best.tried, last.message, f.options.max_iterations));
  p = best.p;
  report.starts_tried = best.tried;
  report.starts_converged = best.converged;
  report.iterations = static_cast<int>(best.summary.iterations.size());
  record_solve(report, best.summary, so.linear_solver_type);
}

// The global stage: every point, with per-test random effects, started from
// the two-stage solution (Schur elimination of the random effects).
void fit_global(FitState& f, FitResult& res) {
  res.sigma_noise = measurement_noise(f);
  random_effect_scales(f, res.sigma_noise);
  build_global_problem(f, res.sigma_noise);
  ceres::Solver::Options gso = solver_options(true, f.options.max_iterations);
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (std::size_t i = 0; i < f.z.size(); ++i)
    if (f.used(i)) ordering->AddElementToGroup(&f.z[i], 0);  // tests left out have no block
  for (auto& pi : f.p) ordering->AddElementToGroup(&pi, 1);
  gso.linear_solver_ordering.reset(ordering);
  ceres::Solver::Summary sum;
  ceres::Solve(gso, f.gproblem.get(), &sum);
  if (!solver_converged(sum))
    throw NumericalError(fmt::format("the global fit of eq. 2 to all points did not converge: {} (--max-iterations, "
                                     "now {})",
                                     sum.message, f.options.max_iterations));
  res.solver.iterations += static_cast<int>(sum.iterations.size());
  record_solve(res.solver, sum, gso.linear_solver_type);
}

// Robust weight of each test (1 without a loss): of its random effect
// (global) or of its residual against the curve (two-stage).
void robust_test_weights(FitState& f) {
  const auto& data = f.data;
  const auto& p = f.p;
  f.test_weight.assign(data.tests.size(), 1.0);
  for (std::size_t i = 0; i < data.tests.size(); ++i) {
    if (!f.used(i)) f.test_weight[i] = 0.0;
    if (!f.used(i) || !f.robust) continue;
    const auto& t = data.tests[i];
    const double r = (t.stiffness - eq2(p[0], p[1], p[2], t.x) * f.k_scale()) / f.scale_si[f.group_of[i]];
    f.test_weight[i] = robust_weight(f.loss.get(), f.gproblem ? f.z[i] : r);
  }
}

}  // namespace swelldem::fit::detail
