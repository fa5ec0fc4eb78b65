#include "swelldem/fit/stiffness_fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <ceres/ceres.h>
#include <fmt/format.h>
#include <glog/logging.h>

#include "swelldem/error.hpp"
#include "swelldem/io/number.hpp"

namespace swelldem::fit {
namespace {

constexpr double kZ95 = 1.959963984540054;
constexpr double kRelFloor = 1e-6;  // smallest relative scatter used as a weight (exact synthetic data)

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

// eq. 2 with k0 = p0 · k_scale: k(x)/k_scale = p0 [β + (1 − β) e^(−γ x)].
template <typename T>
T eq2(const T& p0, const T& beta, const T& gamma, double x) {
  return p0 * (beta + (1.0 - beta) * exp(-gamma * x));
}

// Two-stage residual: (y − k(x)/k_scale) / s, with y and s in units of k_scale.
struct MeanResidual {
  double x, y, inv_s;
  template <typename T>
  bool operator()(const T* p0, const T* beta, const T* gamma, T* r) const {
    r[0] = (y - eq2(p0[0], beta[0], gamma[0], x)) * inv_s;
    return true;
  }
};

// Global residual of one point: (F − (k(x)/k_scale + t z) c) / σ, with
// c = k_scale · 2r · δ and t = τ_g / k_scale.
struct PointResidual {
  double x, c, f, inv_sigma, t;
  template <typename T>
  bool operator()(const T* p0, const T* beta, const T* gamma, const T* z, T* r) const {
    r[0] = (f - (eq2(p0[0], beta[0], gamma[0], x) + t * z[0]) * c) * inv_sigma;
    return true;
  }
};

// All points of one test in one residual block (used without a loss, where
// the block's squared norm is the sum over its points): the same problem as
// one block per point, with far fewer blocks for Ceres to manage.
struct TestPointsResidual {
  double x, inv_sigma, t;
  std::vector<double> c, f;
  template <typename T>
  bool operator()(const T* p0, const T* beta, const T* gamma, const T* z, T* r) const {
    const T K = eq2(p0[0], beta[0], gamma[0], x) + t * z[0];
    for (std::size_t j = 0; j < c.size(); ++j) r[j] = (f[j] - K * c[j]) * inv_sigma;
    return true;
  }
};

// The random effect's own residual: z ~ N(0, 1).
struct PriorResidual {
  template <typename T>
  bool operator()(const T* z, T* r) const {
    r[0] = z[0];
    return true;
  }
};

std::unique_ptr<ceres::LossFunction> make_loss(Loss loss, double scale) {
  switch (loss) {
    case Loss::none: return nullptr;
    case Loss::huber: return std::make_unique<ceres::HuberLoss>(scale > 0 ? scale : 1.345);
    case Loss::cauchy: return std::make_unique<ceres::CauchyLoss>(scale > 0 ? scale : 2.385);
  }
  return nullptr;
}

double robust_weight(const ceres::LossFunction* loss, double r) {
  if (loss == nullptr) return 1.0;
  double rho[3];
  loss->Evaluate(r * r, rho);
  return rho[1];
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

struct Start {
  std::array<double, 3> p;  // p0 (k0 / k_scale), beta, gamma
};

// The fit's data in scaled units, whatever the mode's residuals.
struct Setup {
  double k_scale = 1.0;
  std::array<bool, 3> free{};
  std::array<double, 3> fixed_value{};  // scaled (k0 / k_scale)
  std::vector<double> gx, gy, gs;       // group x, mean/k_scale, weight scale/k_scale
};

// Profile with both linear parameters free: y = a + b e^(−γ x) with a = p0 β,
// b = p0 (1 − β) from the 2×2 normal equations, clamped onto the bounds
// (a = 0: β → 0; b = 0: β = 1, no softening) when the solution leaves them.
bool profile_linear_pair(const Setup& s, double gamma, double& p0, double& beta) {
  const std::size_t n = s.gx.size();
  auto w = [&](std::size_t i) { return 1.0 / (s.gs[i] * s.gs[i]); };
  double s11 = 0, s12 = 0, s22 = 0, t1 = 0, t2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = std::exp(-gamma * s.gx[i]);
    s11 += w(i);
    s12 += w(i) * e;
    s22 += w(i) * e * e;
    t1 += w(i) * s.gy[i];
    t2 += w(i) * s.gy[i] * e;
  }
  const double det = s11 * s22 - s12 * s12;
  double a = 0, b = 0;
  if (std::abs(det) > 1e-14 * s11 * s22) {
    a = (s22 * t1 - s12 * t2) / det;
    b = (s11 * t2 - s12 * t1) / det;
  }
  if (!(std::abs(det) > 1e-14 * s11 * s22) || a < 0 || b < 0) {
    const double b0 = s22 > 0 ? t2 / s22 : 0.0;
    double c0 = 0, c1 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = std::exp(-gamma * s.gx[i]);
      c0 += w(i) * (s.gy[i] - b0 * e) * (s.gy[i] - b0 * e);
      c1 += w(i) * (s.gy[i] - t1 / s11) * (s.gy[i] - t1 / s11);
    }
    if (c0 <= c1) {
      a = 0;
      b = b0;
    } else {
      a = t1 / s11;
      b = 0;
    }
  }
  p0 = a + b;
  if (!(p0 > 0)) return false;
  beta = a / p0;
  return true;
}

// Weighted least squares of y = a + b e^(−γ x) for given γ with the fixed
// parameters imposed; returns the start and its cost. Used for the profile scan.
bool profile_point(const Setup& s, double gamma, Start& out, double& cost) {
  const bool fk = !s.free[0], fb = !s.free[1];
  double p0 = 0, beta = 0;
  const std::size_t n = s.gx.size();
  auto w = [&](std::size_t i) { return 1.0 / (s.gs[i] * s.gs[i]); };
  if (fk && fb) {
    p0 = s.fixed_value[0];
    beta = s.fixed_value[1];
  } else if (fb) {
    beta = s.fixed_value[1];
    double num = 0, den = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double h = beta + (1 - beta) * std::exp(-gamma * s.gx[i]);
      num += w(i) * s.gy[i] * h;
      den += w(i) * h * h;
    }
    if (!(den > 0)) return false;
    p0 = num / den;
  } else if (fk) {
    p0 = s.fixed_value[0];
    double num = 0, den = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = std::exp(-gamma * s.gx[i]);
      num += w(i) * (s.gy[i] - p0 * e) * (1 - e);
      den += w(i) * p0 * (1 - e) * (1 - e);
    }
    beta = den > 0 ? num / den : 0.01;
  } else if (!profile_linear_pair(s, gamma, p0, beta)) {
    return false;
  }
  if (!(p0 > 0) || !std::isfinite(p0)) return false;
  beta = std::clamp(beta, 1e-4, 1.0);
  out.p = {p0, beta, gamma};
  cost = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (s.gy[i] - eq2(p0, beta, gamma, s.gx[i])) / s.gs[i];
    cost += r * r;
  }
  return std::isfinite(cost);
}

// The log-linear start: ln k ≈ ln k0 − γ x for small β, weighted by
// var(ln y) ≈ (s/y)², with the fixed parameters imposed.
Start log_linear_start(const Setup& s) {
  const std::size_t n = s.gx.size();
  const double x_max = *std::max_element(s.gx.begin(), s.gx.end());
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ly = std::log(std::max(s.gy[i], 1e-300));
    const double w = (s.gy[i] / s.gs[i]) * (s.gy[i] / s.gs[i]);  // var(ln y) ≈ (s/y)²
    sw += w;
    sx += w * s.gx[i];
    sy += w * ly;
    sxx += w * s.gx[i] * s.gx[i];
    sxy += w * s.gx[i] * ly;
  }
  Start st;
  const double beta = s.free[1] ? 0.01 : s.fixed_value[1];
  double slope = 0, icpt = sy / sw;
  if (!s.free[0]) {
    icpt = std::log(s.fixed_value[0]);
    slope = sxx > 0 ? (sxy - icpt * sx) / sxx : 0.0;
  } else if (!s.free[2]) {
    slope = -s.fixed_value[2];
    icpt = (sy - slope * sx) / sw;
  } else {
    const double det = sw * sxx - sx * sx;
    slope = det > 0 ? (sw * sxy - sx * sy) / det : 0.0;
    icpt = (sy - slope * sx) / sw;
  }
  st.p = {s.free[0] ? std::exp(icpt) : s.fixed_value[0], beta,
          s.free[2] ? std::max(-slope, 0.1 / std::max(x_max, 1e-12)) : s.fixed_value[2]};
  return st;
}

// Adds to `starts` the local minima of a profile scan over γ, best first, one
// per basin (the grid span between the neighbouring local maxima), none in a
// basin a start already lies in and none whose profile cost is over 1.5 × the
// best: Ceres only descends within a basin and the profile is exact in the
// linear parameters, so such a start cannot win (on the shipped data: a
// spurious basin near γ = 60 at 40 × the cost).
void add_profile_starts(const Setup& s, int max_starts, std::vector<Start>& starts) {
  const double x_max = *std::max_element(s.gx.begin(), s.gx.end());
  std::vector<double> grid;
  if (s.free[2]) {
    grid.push_back(0.0);
    const double lo = 0.1 / std::max(x_max, 1e-12), hi = 30.0 / std::max(x_max, 1e-12);
    const int m = 40;
    for (int i = 0; i < m; ++i) grid.push_back(lo * std::pow(hi / lo, i / double(m - 1)));
  } else {
    grid.push_back(s.fixed_value[2]);
  }
  std::vector<Start> pts(grid.size());
  std::vector<double> cost(grid.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> ok(grid.size(), false);
  for (std::size_t i = 0; i < grid.size(); ++i) ok[i] = profile_point(s, grid[i], pts[i], cost[i]);
  std::vector<std::size_t> minima;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!ok[i]) continue;
    const bool left = i == 0 || !ok[i - 1] || cost[i] <= cost[i - 1];
    const bool right = i + 1 == grid.size() || !ok[i + 1] || cost[i] <= cost[i + 1];
    if (left && right) minima.push_back(i);
  }
  std::sort(minima.begin(), minima.end(), [&](std::size_t a, std::size_t b) { return cost[a] < cost[b]; });
  auto basin = [&](std::size_t m) {
    std::size_t lo = m, hi = m;
    while (lo > 0 && ok[lo - 1] && cost[lo - 1] >= cost[lo]) --lo;
    while (hi + 1 < grid.size() && ok[hi + 1] && cost[hi + 1] >= cost[hi]) ++hi;
    return std::pair<double, double>(lo == 0 ? -1.0 : grid[lo], hi + 1 == grid.size() ? 1e300 : grid[hi]);
  };
  const double best_cost = minima.empty() ? 0.0 : cost[minima.front()];
  for (std::size_t i : minima) {
    if (static_cast<int>(starts.size()) >= max_starts) break;
    if (cost[i] > 1.5 * best_cost) break;
    const auto [g_lo, g_hi] = basin(i);
    bool covered = false;
    for (const auto& o : starts) covered = covered || (o.p[2] >= g_lo && o.p[2] <= g_hi);
    if (covered) continue;
    Start st = pts[i];
    if (s.free[2] && st.p[2] <= 0.0) st.p[2] = 0.1 / std::max(x_max, 1e-12);  // off the bound
    starts.push_back(st);
  }
}

// Starting points: the log-linear fit, then the profile scan's minima.
std::vector<Start> starting_points(const Setup& s, int max_starts) {
  std::vector<Start> starts{log_linear_start(s)};
  if (max_starts > 1) add_profile_starts(s, max_starts, starts);
  return starts;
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

std::string join_names(const std::vector<int>& idx) {
  std::string s;
  for (std::size_t i = 0; i < idx.size(); ++i) {
    if (i > 0) s += i + 1 == idx.size() ? " and " : ", ";
    s += kParameterNames[static_cast<std::size_t>(idx[i])];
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

// A refusal whose message is "problem: advice"; the model choice quotes the
// problem alone.
class Refusal : public NumericalError {
 public:
  Refusal(const std::string& problem, const std::string& advice)
      : NumericalError(problem + ": " + advice), problem_(problem) {}
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

struct Solved {
  std::array<double, 3> p{};
  ceres::Solver::Summary summary;
  int tried = 0, converged = 0;
};

// ---- the stages of fit_stiffness, in the order it runs them ---------------

constexpr std::size_t kLeftOut = static_cast<std::size_t>(-1);

// What one fit carries from stage to stage: the data in scaled units, the
// scatter of each group, the Ceres problems and the parameter blocks they share.
struct FitState {
  FitState(const CompressionData& d, const FitOptions& o)
      : data(d), options(o), robust(o.loss != Loss::none), uniform(o.weights == Weights::uniform) {}
  const CompressionData& data;
  const FitOptions& options;
  const bool robust, uniform;
  // The tests the fit uses: every test, or all but the brittle ones. groups
  // are the groups of those tests (indices into data.tests), data_group the
  // index of each in data.groups, group_of the fit group of each test.
  std::vector<CompressionGroup> groups;
  std::vector<std::size_t> data_group;
  std::vector<std::size_t> group_of;  // kLeftOut for a test the fit leaves out
  Setup s;
  std::vector<double> robust_sd;  // robust (MAD) scatter of each group, floored (N/m²)
  std::vector<double> scale_si;   // per-residual scale of each group (N/m²)
  std::unique_ptr<ceres::LossFunction> loss;  // outlives the problems, which do not own it
  std::array<double, 3> p{};      // the parameter blocks: k0 / k_scale, beta_k, gamma_k
  std::vector<double> z, tau;     // global mode: each test's random effect, each group's τ_g (N/m²)
  std::unique_ptr<ceres::Problem> problem;   // two-stage
  std::unique_ptr<ceres::Problem> gproblem;  // global (null in two-stage mode)
  std::vector<double> test_weight;           // robust weight of each test (1 without a loss)

  ceres::Problem& fitted() { return gproblem ? *gproblem : *problem; }
  double k_scale() const { return s.k_scale; }
  bool used(std::size_t test) const { return group_of[test] != kLeftOut; }
  double x_max() const { return groups.back().x; }
};

// The tests the fit uses. Brittle::include: all of them, in the groups as
// read. Brittle::exclude: a test whose window R² is below min_r2 is left out
// and its group's statistics are those of the others (a group left without
// tests drops out of the fit).
void select_tests(FitState& f, FitResult& res) {
  const auto& data = f.data;
  f.group_of.assign(data.tests.size(), kLeftOut);
  for (const auto& t : data.tests) res.n_brittle += t.r2 < f.options.min_r2 ? 1 : 0;
  const bool exclude = f.options.brittle == Brittle::exclude && res.n_brittle > 0;
  for (std::size_t g = 0; g < data.groups.size(); ++g) {
    const auto& G = data.groups[g];
    std::vector<std::size_t> kept;
    for (std::size_t i : G.tests)
      if (!exclude || !(data.tests[i].r2 < f.options.min_r2)) kept.push_back(i);
    res.n_excluded += G.tests.size() - kept.size();
    if (kept.empty()) continue;
    for (std::size_t i : kept) f.group_of[i] = f.groups.size();
    f.data_group.push_back(g);
    f.groups.push_back(kept.size() == G.tests.size() ? G : summarise_group(data.tests, G.x, kept));
  }
  if (f.groups.empty()) throw InputError(fmt::format("every test has a window R2 below --min-r2 {:g}: nothing left "
                                                     "to fit with --brittle exclude", f.options.min_r2));
  for (std::size_t i = 0; i < data.tests.size(); ++i)
    if (f.used(i)) res.n_points += data.tests[i].n_window;
}

ceres::Problem::Options problem_options() {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = false;
  return po;
}

void check_options(const CompressionData& data, const FitOptions& options) {
  if (data.groups.empty() || data.tests.empty()) throw InputError("no compression tests to fit");
  if (options.starts < 1) throw InputError("--starts must be >= 1");
  if (options.max_iterations < 1) throw InputError("--max-iterations must be >= 1");
  if (options.loss_scale < 0 || !std::isfinite(options.loss_scale)) throw InputError("--loss-scale must be > 0");
  if (!(options.lack_of_fit_level > 0 && options.lack_of_fit_level < 1))
    throw InputError(fmt::format("--lack-of-fit-level must be in (0, 1), got {}", options.lack_of_fit_level));
  if (!(options.beta_level > 0 && options.beta_level < 1))
    throw InputError(fmt::format("the level of the beta_k test must be in (0, 1), got {}", options.beta_level));
  for (std::size_t i = 0; i < 3; ++i) {
    if (!options.fixed[i]) continue;
    const double v = *options.fixed[i];
    const bool ok = i == 0 ? v > 0 : i == 1 ? (v > 0 && v <= 1) : v >= 0;
    if (!ok)
      throw InputError(fmt::format("--fix {}={}: outside its range ({})", kParameterNames[i], v,
                                   i == 0 ? "k0 > 0" : i == 1 ? "0 < beta_k <= 1" : "gamma_k >= 0"));
  }
}

// The stiffness scale (largest group mean, or a fixed k0) and the fixed values
// in scaled units (check_options() has checked them against the bounds of eq. 2).
Setup make_setup(const std::vector<CompressionGroup>& groups, const FitOptions& options) {
  Setup s;
  double k_scale = 0;
  for (const auto& g : groups) k_scale = std::max(k_scale, g.mean);
  if (options.fixed[0]) k_scale = *options.fixed[0];
  if (!(k_scale > 0)) throw InputError("all apparent stiffnesses are zero: nothing to fit");
  s.k_scale = k_scale;
  for (std::size_t i = 0; i < 3; ++i) {
    s.free[i] = !options.fixed[i].has_value();
    if (!s.free[i]) s.fixed_value[i] = i == 0 ? *options.fixed[i] / k_scale : *options.fixed[i];
  }
  return s;
}

void check_determined(const FitState& f, std::size_t n_free) {
  if (n_free == 0) throw InputError("every parameter is fixed: nothing to fit");
  if (f.groups.size() < n_free)
    throw InputError(f.data.water_column,
                     fmt::format("{} distinct water content{} but {} free parameters: eq. 2 is under-determined; "
                                 "fix parameters with --fix (e.g. --fix beta_k=0.01) or add water contents",
                                 f.groups.size(), f.groups.size() == 1 ? "" : "s", n_free));
}

// Weights 1/SE² need a scatter per group: at least 2 tests (3 with a robust loss).
void check_group_sizes(const FitState& f) {
  for (const auto& g : f.groups) {
    const std::size_t need = f.robust ? 3 : 2;
    if (!f.uniform && g.count < need) {
      const auto& t = f.data.tests[g.tests.front()];
      Location where = f.data.water_column;
      where.line = t.line.empty() ? 0 : t.line.front();
      throw InputError(where, fmt::format("water content {:g} has {} test{}: {} need at least {} tests per water "
                                          "content to estimate the scatter; use --weights uniform or add tests",
                                          g.x, g.count, g.count == 1 ? "" : "s",
                                          f.robust ? "a robust loss and weights 1/SE²" : "weights 1/SE²", need));
    }
  }
}

// The group scatter used for weights and for flagging, the scaled group data,
// and the per-residual scale of each group (N/m²): the SE of the mean
// (two-stage), the robust scatter of one test (robust two-stage), or uniform.
void group_scales(FitState& f) {
  const auto& data = f.data;
  const double k_scale = f.k_scale();
  f.robust_sd.resize(f.groups.size());
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    f.robust_sd[g] = std::max(G.mad_sd, kRelFloor * std::max(std::abs(G.median), 1e-3 * k_scale));
    f.s.gx.push_back(G.x);
    f.s.gy.push_back(G.mean / k_scale);
    const double se =
        f.uniform ? 1.0 : std::max(G.se, kRelFloor * std::max(std::abs(G.mean), 1e-3 * k_scale)) / k_scale;
    f.s.gs.push_back(se);
  }
  // pooled robust scatter for uniform robust fits
  double pooled_robust = 0;
  {
    std::vector<double> dev;
    for (std::size_t i = 0; i < data.tests.size(); ++i)
      if (f.used(i)) dev.push_back(std::abs(data.tests[i].stiffness - f.groups[f.group_of[i]].median));
    std::sort(dev.begin(), dev.end());
    pooled_robust = std::max(1.4826 * dev[dev.size() / 2], kRelFloor * k_scale);
  }
  f.scale_si.resize(f.groups.size());
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    if (f.uniform)
      f.scale_si[g] = f.robust ? pooled_robust : 1.0;  // 1 N/m²: the reduced χ² is then the residual variance
    else
      f.scale_si[g] =
          f.robust ? f.robust_sd[g] : std::max(G.se, kRelFloor * std::max(std::abs(G.mean), 1e-3 * k_scale));
  }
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

void record_solve(SolverReport& r, const ceres::Solver::Summary& sum, ceres::LinearSolverType solver) {
  r.initial_cost = sum.initial_cost;
  r.final_cost = sum.final_cost;
  r.termination = ceres::TerminationTypeToString(sum.termination_type);
  r.message = sum.message;
  r.linear_solver = ceres::LinearSolverTypeToString(solver);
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
    what += fmt::format("{} = {:.6g}", kParameterNames[static_cast<std::size_t>(i)], v);
  }
  throw Refusal(fmt::format("the fit ended on the bound of {} ({})", join_names(at), what), bound_reason(f));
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

// Why ceres::Covariance found the problem rank deficient, as advice.
std::string rank_deficiency_reason(FitState& f) {
  const std::vector<int> weak = weak_direction(f.fitted(), f.p, f.s.free);
  if (weak == std::vector<int>{2} && !f.s.free[1] && f.s.fixed_value[1] >= 1.0)
    return "with beta_k = 1 the stiffness does not depend on gamma_k: also fix gamma_k=0 to fit a constant k0";
  if (weak == std::vector<int>{1} && !f.s.free[2] && f.s.fixed_value[2] == 0.0)
    return "with gamma_k = 0 the stiffness does not depend on beta_k: also fix beta_k=1 to fit a constant k0";
  if (weak.size() == 1)
    return fmt::format("the fit does not change with {}; fix it", kParameterNames[static_cast<std::size_t>(weak[0])]);
  return fmt::format("{} cannot be identified together: {}", join_names(weak), fix_advice(f.x_max()));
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
  for (std::size_t i = 0; i < 3; ++i) {
    auto& e = res.parameters[i];
    e.value = i == 0 ? f.p[0] * f.k_scale() : f.p[i];
    e.fixed = !f.s.free[i];
    e.se = e.fixed ? 0.0
                   : (f.options.covariance ? std::sqrt(std::max(0.0, cov(static_cast<int>(i), static_cast<int>(i))))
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
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& e = res.parameters[i];
    if (e.fixed) continue;
    const bool out = i == 0 ? e.ci_low <= 0 : i == 1 ? (e.ci_low <= 0 || e.ci_high > 1) : e.ci_low < 0;
    if (out && i == 0) k0_out = true;
    if (out && i > 0) bad.push_back(static_cast<int>(i));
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
      const auto& e = res.parameters[static_cast<std::size_t>(i)];
      detail += fmt::format("{}{} = {:.4g}, 95 % interval [{:.4g}, {:.4g}]", detail.empty() ? "" : "; ",
                            kParameterNames[static_cast<std::size_t>(i)], e.value, e.ci_low, e.ci_high);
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
                                       res.parameters[0].ci_low, res.parameters[0].ci_high));
}

// Each group's mean (of the tests the fit used) against the curve; RMSE and
// R² of the group means. A group the fit left without tests has count 0.
void group_results(const FitState& f, FitResult& res) {
  const auto& data = f.data;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  res.groups.assign(data.groups.size(), GroupFit{});
  for (std::size_t g = 0; g < data.groups.size(); ++g) {
    auto& o = res.groups[g];
    o.x = data.groups[g].x;
    o.fitted = res.stiffness(data.groups[g].x);
    o.band_se = res.stiffness_se(data.groups[g].x);
    o.mean = o.sd = o.se = o.residual = nan;
  }
  double ss = 0, mean_of_means = 0;
  for (const auto& g : f.groups) mean_of_means += g.mean;
  mean_of_means /= static_cast<double>(f.groups.size());
  double ss_tot = 0;
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    auto& o = res.groups[f.data_group[g]];
    o.count = G.count;
    o.mean = G.mean;
    o.sd = G.sd;
    o.se = G.se;
    o.residual = G.mean - o.fitted;
    o.z = G.se > 0 ? o.residual / G.se : 0.0;
    o.tau = f.tau[g];
    ss += o.residual * o.residual;
    ss_tot += (G.mean - mean_of_means) * (G.mean - mean_of_means);
  }
  res.rmse = std::sqrt(ss / static_cast<double>(f.groups.size()));
  res.r2 = ss_tot > 0 ? 1.0 - ss / ss_tot : 1.0;
}

// Lack of fit: each group's t = (mean − k(x_g)) / SE with n_g − 1 degrees of
// freedom becomes the normal score u with the same tail probability, and
// Σ u² is compared with χ²(groups − free parameters). Mapping t to u first
// keeps the level: Σ t² against χ² rejects correct data at about twice the
// level with ~10 tests per group (their SEs are estimates). The SE is floored
// as the weights are, so exact synthetic data do not divide by zero.
// Uniform weights assume one variance for every test: there the test is the
// classical one, F = [Σ n_g r_g² / (G − p)] / [Σ (n_g − 1) sd_g² / (N − G)]
// against F(G − p, N − G) (lack of fit against pure error).
void lack_of_fit_uniform(const FitState& f, FitResult& res) {
  LackOfFit& l = res.lack_of_fit;
  double ss_lof = 0, ss_pe = 0, n = 0;
  std::vector<std::pair<double, std::size_t>> by_z;
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    const double r = res.groups[f.data_group[g]].residual, count = static_cast<double>(G.count);
    ss_lof += count * r * r;
    ss_pe += (count - 1.0) * G.sd * G.sd;
    n += count;
    by_z.emplace_back(std::abs(res.groups[f.data_group[g]].z), f.data_group[g]);
  }
  const double groups = static_cast<double>(f.groups.size());
  l.dof = groups - static_cast<double>(res.n_free);
  const double pe_dof = n - groups;
  l.tested = l.dof >= 1 && pe_dof >= 1 && ss_pe > 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  l.statistic = l.tested ? (ss_lof / l.dof) / (ss_pe / pe_dof) : nan;
  l.p_value =
      l.tested ? boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(l.dof, pe_dof),
                                                          l.statistic))
               : nan;
  l.rejected = l.tested && l.p_value < l.level;
  std::sort(by_z.begin(), by_z.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < by_z.size() && i < 3; ++i) l.worst_groups.push_back(by_z[i].second);
}

void lack_of_fit(const FitState& f, FitResult& res) {
  LackOfFit& l = res.lack_of_fit;
  l.level = f.options.lack_of_fit_level;
  if (f.uniform) return lack_of_fit_uniform(f, res);
  std::vector<std::pair<double, std::size_t>> by_z;
  double sum = 0, n = 0;
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    if (G.count < 2) continue;
    const double se = std::max(G.se, kRelFloor * std::max(std::abs(G.mean), 1e-3 * f.k_scale()));
    const double t = res.groups[f.data_group[g]].residual / se;
    const boost::math::students_t_distribution<double> student(static_cast<double>(G.count) - 1.0);
    // the tail the t lies in, so that |u| is exact far out in either tail
    const double tail = boost::math::cdf(boost::math::complement(student, std::abs(t)));
    const double u = tail > 0 ? -boost::math::quantile(boost::math::normal_distribution<double>(), tail) : 40.0;
    sum += u * u;
    n += 1;
    by_z.emplace_back(std::abs(t), f.data_group[g]);
  }
  l.dof = n - static_cast<double>(res.n_free);
  l.tested = l.dof >= 1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  l.statistic = l.tested ? sum : nan;
  l.p_value = l.tested ? boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(l.dof),
                                                                  sum))
                       : nan;
  l.rejected = l.tested && l.p_value < l.level;
  std::sort(by_z.begin(), by_z.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < by_z.size() && i < 3; ++i) l.worst_groups.push_back(by_z[i].second);
}

// Global mode: a test's random effect, and the mean robust weight of its
// window points; adds the squared point residuals to `ssp`.
void point_results(const FitState& f, const FitResult& res, std::size_t i, TestFit& o, double& ssp) {
  const auto& t = f.data.tests[i];
  o.effect = f.tau[f.group_of[i]] * f.z[i];
  const double K = (o.fitted + o.effect) * t.diameter;
  double wsum = 0;
  for (std::size_t j = 0; j < t.force.size(); ++j) {
    const double d = t.displacement[j];
    if (!in_window(d, f.data.window)) continue;
    ssp += (t.force[j] - K * d) * (t.force[j] - K * d);
    wsum += robust_weight(f.loss.get(), (t.force[j] - K * d) / res.sigma_noise);
  }
  o.point_weight = wsum / static_cast<double>(t.n_window);
}

// A test is flagged for a low R² in the window (a brittle break) or for a
// robust z beyond flag_z against the other tests of its water content.
void flag_test(const FitOptions& options, const CompressionTest& t, TestFit& o) {
  if (t.r2 < options.min_r2) {
    o.flagged = true;
    o.reason = fmt::format("R2 = {:.3f} < {:g}: brittle break or non-linear curve in the window{}", t.r2,
                           options.min_r2, o.excluded ? "; left out of the fit" : "");
  }
  if (std::abs(o.z) > options.flag_z) {
    o.flagged = true;
    o.reason += fmt::format("{}robust z = {:.1f} against the other tests at its water content: outlier",
                            o.reason.empty() ? "" : "; ", o.z);
  }
}

// Rousseeuw and Croux's Qn: d_n · 2.2219 · the k-th smallest of the n(n−1)/2
// distances |k_i − k_j|, k = h(h−1)/2 with h = ⌊n/2⌋ + 1; d_n their
// small-sample factor (n > 9: n/(n + 1.4) odd, n/(n + 3.8) even). A standard
// deviation for normal data like the MAD's, with 50 % breakdown too, but
// steadier on ~10 tests: the flag rule |z| > 3.5 marks 0.5 % of clean normal
// tests with Qn against 1.7 % with the MAD (n = 10, simulated).
double qn_scatter(const CompressionData& data, const CompressionGroup& g) {
  const std::size_t n = g.tests.size();
  if (n < 2) return 0.0;
  std::vector<double> dist;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      dist.push_back(std::abs(data.tests[g.tests[a]].stiffness - data.tests[g.tests[b]].stiffness));
  const std::size_t h = n / 2 + 1, k = h * (h - 1) / 2;
  std::nth_element(dist.begin(), dist.begin() + static_cast<std::ptrdiff_t>(k - 1), dist.end());
  constexpr double small[10] = {0, 0, 0.399, 0.994, 0.512, 0.844, 0.611, 0.857, 0.669, 0.872};
  const double nd = static_cast<double>(n);
  const double dn = n <= 9 ? small[n] : n % 2 == 1 ? nd / (nd + 1.4) : nd / (nd + 3.8);
  return dn * 2.2219 * dist[k - 1];
}

// Each test against the curve, its robust weight and its flags. The z of a
// test is (k − median) / Qn scatter of its group as read (every test of the
// group, so a misfit of the curve flags nothing).
void test_results(const FitState& f, FitResult& res) {
  const auto& data = f.data;
  res.tests.resize(data.tests.size());
  for (std::size_t g = 0; g < data.groups.size(); ++g) {
    const auto& G = data.groups[g];
    res.groups[g].flag_scale =
        std::max(qn_scatter(data, G), kRelFloor * std::max(std::abs(G.median), 1e-3 * f.k_scale()));
  }
  double ssp = 0;
  for (std::size_t i = 0; i < data.tests.size(); ++i) {
    const auto& t = data.tests[i];
    auto& o = res.tests[i];
    o.fitted = res.stiffness(t.x);
    o.residual = t.stiffness - o.fitted;
    const auto& G = data.groups[t.group];
    o.z = G.count >= 3 ? (t.stiffness - G.median) / res.groups[t.group].flag_scale : 0.0;
    o.weight = f.test_weight[i];
    o.excluded = !f.used(i);
    if (f.gproblem && f.used(i)) point_results(f, res, i, o, ssp);
    flag_test(f.options, t, o);
    if (o.flagged) res.flagged_tests.push_back(t.id);
  }
  if (f.gproblem) res.rmse_points = std::sqrt(ssp / static_cast<double>(std::max<std::size_t>(res.n_points, 1)));
}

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

FitResult fit_as_given(const CompressionData& data, const FitOptions& options) {
  FitResult r = fit_model(data, options);
  r.beta_choice.by_data = false;
  r.beta_choice.free = !options.fixed[1].has_value();
  r.beta_choice.reason = r.beta_choice.free ? "free, as asked"
                                            : fmt::format("fixed at {:g}, as asked{}", *options.fixed[1],
                                                          *options.fixed[1] == 0.01 ? " (the paper's Table 1)" : "");
  return r;
}

// The fit with beta_k free, when it passes every check a fit must pass
// (converged off the bounds, full-rank covariance, 95 % intervals of beta_k
// and gamma_k inside their ranges, no correlation beyond 0.999) and leaves a
// degree of freedom; otherwise none, and why not. An error of the free fit that
// does not depend on beta_k comes again from the fixed one.
std::optional<FitResult> fit_beta_free(const CompressionData& data, const FitOptions& options, std::string& why_not) {
  FitOptions free_beta = options;
  free_beta.fixed[1].reset();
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

// The model chosen by the data: beta_k is fitted when the fit with it free
// passes every check and the F test rejects beta_k at its fixed value (level
// options.beta_level); otherwise it stays fixed. Deciding by a test of the
// value, not by the width of its interval, keeps beta_k fixed on narrow data
// where a tight-looking interval would be a chance event.
FitResult fit_choosing_beta(const CompressionData& data, const FitOptions& options) {
  const double v = *options.fixed[1];
  const std::string fixed_at = fmt::format("fixed at {:g}{}", v, v == 0.01 ? " (the paper's Table 1)" : "");
  std::string why_not;
  std::optional<FitResult> free = fit_beta_free(data, options, why_not);
  if (!free) {
    FitResult r = fit_model(data, options);
    r.beta_choice = {true, false, fixed_at + ": the data do not identify it (" + why_not + ")"};
    return r;
  }
  const ParameterEstimate& b = free->parameters[1];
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

}  // namespace

int parameter_index(const std::string& name) {
  for (std::size_t i = 0; i < kParameterNames.size(); ++i)
    if (name == kParameterNames[i]) return static_cast<int>(i);
  return -1;
}

double FitResult::stiffness(double x) const {
  return k0() * (beta_k() + (1.0 - beta_k()) * std::exp(-gamma_k() * x));  // eq. 2
}

double FitResult::stiffness_se(double x) const {
  const double e = std::exp(-gamma_k() * x);
  Eigen::Vector3d g(beta_k() + (1.0 - beta_k()) * e, k0() * (1.0 - e), -k0() * (1.0 - beta_k()) * x * e);
  const double v = g.dot(covariance * g);
  return v > 0 ? std::sqrt(v) : 0.0;
}

double student_t95(double dof) {
  if (!(dof >= 1.0)) throw InputError(fmt::format("Student t needs at least 1 degree of freedom (got {})", dof));
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), 0.975);
}

std::string to_string(FitMode m) { return m == FitMode::two_stage ? "two-stage" : "global"; }
std::string to_string(Weights w) { return w == Weights::standard_error ? "se" : "uniform"; }
std::string to_string(Loss l) { return l == Loss::none ? "none" : l == Loss::huber ? "huber" : "cauchy"; }
std::string to_string(Brittle b) { return b == Brittle::include ? "include" : "exclude"; }

FitMode parse_mode(const std::string& s) {
  if (s == "two-stage") return FitMode::two_stage;
  if (s == "global") return FitMode::global;
  throw InputError(fmt::format("unknown fit mode '{}': expected two-stage or global", s));
}
Weights parse_weights(const std::string& s) {
  if (s == "se") return Weights::standard_error;
  if (s == "uniform") return Weights::uniform;
  throw InputError(fmt::format("unknown weights '{}': expected se or uniform", s));
}
Loss parse_loss(const std::string& s) {
  if (s == "none") return Loss::none;
  if (s == "huber") return Loss::huber;
  if (s == "cauchy") return Loss::cauchy;
  throw InputError(fmt::format("unknown loss '{}': expected none, huber or cauchy", s));
}
Brittle parse_brittle(const std::string& s) {
  if (s == "include") return Brittle::include;
  if (s == "exclude") return Brittle::exclude;
  throw InputError(fmt::format("unknown brittle handling '{}': expected include or exclude", s));
}

std::pair<int, double> parse_fix(const std::string& s) {
  const auto eq = s.find('=');
  const std::string name = s.substr(0, eq);
  const int i = parameter_index(name);
  if (eq == std::string::npos || i < 0)
    throw InputError(fmt::format("--fix '{}': expected NAME=VALUE with NAME one of k0, beta_k, gamma_k", s));
  const std::string v = s.substr(eq + 1);
  std::string why;
  const auto value = io::to_real(v, &why);  // the one conversion of every number (io/number.hpp)
  if (!value) throw InputError(fmt::format("--fix '{}': '{}' is not a number: {}", s, v, why));
  return {i, *value};
}

FitResult fit_stiffness(const CompressionData& data, const FitOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  quiet_ceres();
  check_options(data, options);
  FitResult res =
      options.choose_beta && options.fixed[1] ? fit_choosing_beta(data, options) : fit_as_given(data, options);
  res.solver.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace swelldem::fit
