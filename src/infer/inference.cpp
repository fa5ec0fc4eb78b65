// The inference algorithm: design rounds, emulator, MCMC (infer/inference.hpp).
#include "swelldem/infer/inference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/infer/design.hpp"
#include "swelldem/infer/tempered_smc.hpp"

namespace swelldem::infer {
namespace {

constexpr int kPointsPerParameter = 5;

void tell(const InferenceOptions& o, const std::string& what) {
  if (o.stage) o.stage(what);
}

std::vector<int> stiffness_indices(const ParameterSet& p) {
  std::vector<int> out;
  for (int i = 0; i < p.dimension(); ++i)
    if (p.free[static_cast<std::size_t>(i)].name != "tau") out.push_back(i);
  return out;
}

// The z of the fixed values (the starting point), one per free parameter.
Eigen::VectorXd z_of_values(const ParameterSet& p) {
  ParameterValues v;
  v << p.k0, p.beta_k, p.gamma_k, p.tau, p.mu;
  const auto& names = inferable_names();
  Eigen::VectorXd z(p.dimension());
  for (int i = 0; i < p.dimension(); ++i) {
    const auto& prior = p.free[static_cast<std::size_t>(i)];
    const auto at = std::find(names.begin(), names.end(), prior.name) - names.begin();
    z[i] = std::clamp(prior.to_z(v[at]), prior.z_lo(), prior.z_hi());
  }
  return z;
}

Eigen::VectorXd column_quantile(const Eigen::VectorXd& col, double q) {
  std::vector<double> v(col.data(), col.data() + col.size());
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::clamp(q * static_cast<double>(v.size() - 1), 0.0, v.size() - 1.0));
  return Eigen::VectorXd::Constant(1, v[k]);
}

// Step 2: the design box in the stiffness coordinates.
void design_box(InferenceResult& r, double widen_by) {
  const auto d = static_cast<Eigen::Index>(r.stiffness_index.size());
  r.box_lo.resize(d);
  r.box_hi.resize(d);
  for (Eigen::Index s = 0; s < d; ++s) {
    const int i = r.stiffness_index[static_cast<std::size_t>(s)];
    const Prior& prior = r.parameters.free[static_cast<std::size_t>(i)];
    double lo = prior.z_lo(), hi = prior.z_hi();
    if (r.compression_only) {
      const Eigen::VectorXd col = r.compression_only->z.col(i);
      const double a = column_quantile(col, 0.005)[0], b = column_quantile(col, 0.995)[0];
      const double widen = widen_by * std::max(b - a, 1e-6 * (hi - lo));
      lo = std::max(lo, a - widen);
      hi = std::min(hi, b + widen);
    }
    r.box_lo[s] = lo;
    r.box_hi[s] = hi;
  }
}

// The full z with the stiffness coordinates of `design_row`.
Eigen::VectorXd with_stiffness(const InferenceResult& r, Eigen::VectorXd z, const Eigen::VectorXd& design_row) {
  for (std::size_t s = 0; s < r.stiffness_index.size(); ++s) z[r.stiffness_index[s]] = design_row[static_cast<Eigen::Index>(s)];
  return z;
}

Eigen::VectorXd stiffness_of(const InferenceResult& r, const Eigen::VectorXd& z) {
  Eigen::VectorXd s(static_cast<Eigen::Index>(r.stiffness_index.size()));
  for (std::size_t k = 0; k < r.stiffness_index.size(); ++k) s[static_cast<Eigen::Index>(k)] = z[r.stiffness_index[k]];
  return s;
}

struct RoundRuns {
  Eigen::MatrixXd design, means, curves;  // points kept (≥ 1 complete member), their means, every complete run
  std::vector<int> members, group, packing;  // per point; per run: its point and its packing
  int runs = 0, stopped = 0;
};

// Steps 3 and 5: every design point with the same m packings; points without a complete run dropped.
RoundRuns run_round(const InferenceResult& r, const CurveInput& c, const Eigen::MatrixXd& design, int first_group,
                    int m) {
  const Eigen::VectorXd base = z_of_values(r.parameters);
  std::vector<ForwardRun> runs;
  for (Eigen::Index i = 0; i < design.rows(); ++i)
    for (int j = 0; j < m; ++j) {
      const ParameterValues v = r.parameters.values(with_stiffness(r, base, design.row(i).transpose()));
      runs.push_back({law_of(v), j, r.parameters.index("mu") >= 0 ? std::optional<double>(v[4]) : std::nullopt});
    }
  const auto curves = c.model->curves(runs);
  RoundRuns out;
  out.runs = static_cast<int>(runs.size());
  const auto g = static_cast<Eigen::Index>(c.model->grid().size());
  std::vector<Eigen::VectorXd> kept_means, kept_curves;
  std::vector<Eigen::VectorXd> kept_points;
  for (Eigen::Index i = 0; i < design.rows(); ++i) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(g);
    int n = 0;
    for (int j = 0; j < m; ++j) {
      const auto& curve = curves[static_cast<std::size_t>(i * m + j)];
      if (!curve) {
        ++out.stopped;
        continue;
      }
      sum += *curve;
      ++n;
      kept_curves.push_back(*curve);
      out.group.push_back(first_group + static_cast<int>(i));
      out.packing.push_back(j);
    }
    if (n == 0) continue;
    kept_points.push_back(design.row(i).transpose());
    kept_means.push_back(sum / n);
    out.members.push_back(n);
  }
  auto rows = [](const std::vector<Eigen::VectorXd>& v, Eigen::Index cols) {
    Eigen::MatrixXd mtx(static_cast<Eigen::Index>(v.size()), cols);
    for (std::size_t k = 0; k < v.size(); ++k) mtx.row(static_cast<Eigen::Index>(k)) = v[k].transpose();
    return mtx;
  };
  out.design = rows(kept_points, design.cols());
  out.means = rows(kept_means, g);
  out.curves = rows(kept_curves, g);
  return out;
}

// Step 4 for one curve: scatter, emulator, errors, from every run so far.
void fit_curve_model(CurveReport& cr, const RoundRuns& all, const InferenceResult& r) {
  cr.design = all.design;
  cr.design_means = all.means;
  cr.scatter = packing_scatter(all.curves, all.group, all.packing);
  cr.scatter_rms = std::sqrt(cr.scatter.covariance.diagonal().mean());
  cr.emulator.reset();
  cr.loo_rms = 0;
  if (r.stiffness_index.empty()) return;
  const int needed = kPointsPerParameter * static_cast<int>(r.stiffness_index.size());
  if (all.design.rows() < needed)
    throw NumericalError(fmt::format("{}: only {} design points have a complete run (stability guards stopped the "
                                     "others); the emulator needs {}",
                                     cr.label, all.design.rows(), needed));
  auto em = std::make_shared<CurveEmulator>(all.design, all.means, all.members, cr.scatter.covariance, r.box_lo, r.box_hi);
  cr.loo_rms = rms_difference(em->leave_one_out(), all.means);
  cr.components = em->components();
  cr.emulator = std::move(em);
}

void append(RoundRuns& all, const RoundRuns& more) {
  auto stack = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    if (a.rows() == 0) return b;
    Eigen::MatrixXd s(a.rows() + b.rows(), b.cols());
    s << a, b;
    return s;
  };
  all.design = stack(all.design, more.design);
  all.means = stack(all.means, more.means);
  all.curves = stack(all.curves, more.curves);
  all.members.insert(all.members.end(), more.members.begin(), more.members.end());
  all.group.insert(all.group.end(), more.group.begin(), more.group.end());
  all.packing.insert(all.packing.end(), more.packing.begin(), more.packing.end());
  all.runs += more.runs;
  all.stopped += more.stopped;
}

// Step 3 for one curve: the Halton sequence in the box, continued past the points whose every run
// a guard stopped (a region where the model fails leaves no mean to emulate), until `wanted` points
// have a complete run or the next point would take the round past `max_runs`.
RoundRuns first_round(const InferenceResult& r, const CurveInput& c, int wanted, int max_runs, int m) {
  RoundRuns all;
  long drawn = 0;
  for (;;) {
    const int n = std::min(wanted - static_cast<int>(all.design.rows()), (max_runs - all.runs) / m);
    if (n <= 0) break;
    const Eigen::MatrixXd design = r.stiffness_index.empty()
                                       ? Eigen::MatrixXd(1, 0)
                                       : halton_design(r.box_lo, r.box_hi, n, drawn);
    append(all, run_round(r, c, design, static_cast<int>(drawn), m));
    drawn += n;
    if (r.stiffness_index.empty()) break;
  }
  return all;
}

// The joint posterior with every curve's emulated prediction, restricted to the design box.
Posterior joint_posterior(const InferenceResult& r, const std::optional<CompressionLikelihood>& compression,
                          const std::vector<CurveInput>& curves, const InferenceOptions& o) {
  Posterior p;
  p.parameters = r.parameters;
  p.compression = compression;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    CurveLikelihood l(curves[c].measured, r.curves[c].grid, curves[c].x_max, o.noise_sd);
    const InferenceResult* rp = &r;
    p.curves.push_back({std::move(l), [rp, c](const ParameterValues& v) { return rp->predict(c, v); }});
  }
  return p;
}

// The best of a few candidate points (compression-only samples and the design points) as the start.
Eigen::VectorXd best_start(const InferenceResult& r, const LogDensity& f) {
  std::vector<Eigen::VectorXd> candidates = {z_of_values(r.parameters)};
  if (r.compression_only)
    for (Eigen::Index k = 0; k < r.compression_only->z.rows(); k += std::max<Eigen::Index>(1, r.compression_only->z.rows() / 200))
      candidates.push_back(r.compression_only->z.row(k).transpose());
  for (const auto& c : r.curves)
    for (Eigen::Index i = 0; i < c.design.rows(); ++i)
      candidates.push_back(with_stiffness(r, z_of_values(r.parameters), c.design.row(i).transpose()));
  Eigen::VectorXd best = candidates.front();
  double best_lp = -std::numeric_limits<double>::infinity();
  for (const auto& z : candidates)
    if (const double lp = f(z); lp > best_lp) {
      best_lp = lp;
      best = z;
    }
  if (!std::isfinite(best_lp)) throw NumericalError("the joint posterior is zero at every candidate starting point");
  return best;
}

PosteriorSamples sample_joint(const InferenceResult& r, const Posterior& p, const InferenceOptions& o) {
  const LogDensity f = [&](const Eigen::VectorXd& z) {
    const Eigen::VectorXd s = stiffness_of(r, z);
    if ((s.array() < r.box_lo.array()).any() || (s.array() > r.box_hi.array()).any())
      return -std::numeric_limits<double>::infinity();
    return p.log_density(z);
  };
  Eigen::VectorXd spread = 0.05 * (r.parameters.z_hi() - r.parameters.z_lo());
  for (std::size_t s = 0; s < r.stiffness_index.size(); ++s)
    spread[r.stiffness_index[s]] = 0.05 * (r.box_hi[static_cast<Eigen::Index>(s)] - r.box_lo[static_cast<Eigen::Index>(s)]);
  return sample_posterior(f, best_start(r, f), spread, o.sampler);
}

// Step 5's points: evenly spaced rows of the posterior samples, in stiffness coordinates.
Eigen::MatrixXd refinement_points(const InferenceResult& r, const PosteriorSamples& s, int n) {
  Eigen::MatrixXd out(n, static_cast<Eigen::Index>(r.stiffness_index.size()));
  for (int k = 0; k < n; ++k) {
    const Eigen::Index row = (2 * k + 1) * s.z.rows() / (2 * n);
    out.row(k) = stiffness_of(r, s.z.row(row).transpose()).transpose();
  }
  return out;
}

}  // namespace

CurvePrediction InferenceResult::predict(std::size_t c, const ParameterValues& v) const {
  const CurveReport& cr = curves[c];
  const Eigen::MatrixXd own = cr.scatter.covariance * (1.0 + 1.0 / members);
  if (!cr.emulator) return {cr.design_means.colwise().mean().transpose(), own};
  Eigen::VectorXd z(static_cast<Eigen::Index>(stiffness_index.size()));
  const auto& names = inferable_names();
  for (std::size_t s = 0; s < stiffness_index.size(); ++s) {
    const Prior& prior = parameters.free[static_cast<std::size_t>(stiffness_index[s])];
    z[static_cast<Eigen::Index>(s)] = prior.to_z(v[std::find(names.begin(), names.end(), prior.name) - names.begin()]);
  }
  CurvePrediction p = cr.emulator->predict(z);
  p.covariance += own;
  return p;
}

int minimum_budget(int stiffness_free, int curves, const InferenceOptions& o) {
  const int round1 = std::max(1, kPointsPerParameter * stiffness_free);
  const int points = static_cast<int>(std::ceil(round1 / o.first_round));
  return points * o.members * curves;
}

void check_budget(int d, int curves, const InferenceOptions& o) {
  if (o.budget < minimum_budget(d, curves, o))
    throw InputError(Location{o.budget_option, 0, 0, ""},
                     fmt::format("a budget of {} model runs is below what the design needs: {} for {} free stiffness "
                                 "parameter(s), {} curve(s) and {} packings per point ({} points per parameter in the "
                                 "first round)",
                                 o.budget, minimum_budget(d, curves, o), d, curves, o.members, kPointsPerParameter));
}

namespace {

// Step 5 for one curve: `n` points of the joint posterior run, the round-1 emulator's error at them
// (before they are used), then the curve's scatter and emulator made again from every run.
void refine_curve(InferenceResult& r, const CurveInput& c, std::size_t k, RoundRuns& all, int n, int m) {
  const Eigen::MatrixXd design = refinement_points(r, r.joint, n);
  const RoundRuns more = run_round(r, c, design, 1 + all.group.back(), m);
  RoundReport rep{n, more.runs, more.stopped};
  Eigen::MatrixXd predicted(more.design.rows(), more.means.cols());
  for (Eigen::Index i = 0; i < more.design.rows(); ++i)
    predicted.row(i) = r.curves[k].emulator->predict(more.design.row(i).transpose()).mean.transpose();
  if (more.design.rows() > 0) rep.held_out_rms = rms_difference(predicted, more.means);
  r.curves[k].rounds.push_back(rep);
  append(all, more);
  fit_curve_model(r.curves[k], all, r);
  r.model_runs += more.runs;
}

}  // namespace

InferenceResult run_inference(const ParameterSet& parameters, const std::optional<CompressionLikelihood>& compression,
                              const std::vector<CurveInput>& curves, const InferenceOptions& o) {
  InferenceResult r;
  r.parameters = parameters;
  r.members = o.members;
  r.box_widen = o.box_widen;
  r.stiffness_index = stiffness_indices(parameters);
  const int d = static_cast<int>(r.stiffness_index.size());
  if (curves.empty()) throw InputError("no measured curve to infer from (--measured FILE --force F)");
  check_budget(d, static_cast<int>(curves.size()), o);
  if (compression && d > 0) {
    tell(o, "compression-only posterior");
    Posterior p{parameters, compression, {}};
    SmcOptions smc = o.smc;
    smc.seed = o.sampler.seed;
    r.compression_only = tempered_smc([&](const Eigen::VectorXd& z) { return p.log_density(z); }, parameters.z_lo(),
                                      parameters.z_hi(), smc);
  }
  design_box(r, o.box_widen);
  // Each curve's share of the budget; round 1 may spend on replacing stopped points what leaves
  // at least half of round 2, and round 2 has what round 1 left.
  const int share = o.budget / static_cast<int>(curves.size());
  const int points = share / o.members;
  const int round1 = d == 0 ? 1 : static_cast<int>(std::ceil(o.first_round * points));
  const int round2 = d == 0 ? 0 : points - round1;
  const int round1_cap = o.members * (points - (round2 + 1) / 2);
  std::vector<RoundRuns> all(curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    tell(o, fmt::format("{}: round 1, {} points x {} packings", curves[c].label, round1, o.members));
    all[c] = first_round(r, curves[c], round1, round1_cap, o.members);
    CurveReport cr;
    cr.label = curves[c].label;
    cr.grid = curves[c].model->grid();
    cr.rounds.push_back({all[c].runs / o.members, all[c].runs, all[c].stopped});
    fit_curve_model(cr, all[c], r);
    r.curves.push_back(std::move(cr));
    r.model_runs += all[c].runs;
  }
  Posterior joint = joint_posterior(r, compression, curves, o);
  tell(o, "joint posterior");
  r.joint = sample_joint(r, joint, o);
  if (round2 > 0) {
    for (std::size_t c = 0; c < curves.size(); ++c) {
      const int n = (share - all[c].runs) / o.members;
      tell(o, fmt::format("{}: round 2, {} points where the posterior lies", curves[c].label, n));
      if (n > 0) refine_curve(r, curves[c], c, all[c], n, o.members);
    }
    tell(o, "joint posterior, refined");
    r.joint = sample_joint(r, joint, o);
  }
  return r;
}

}  // namespace swelldem::infer
