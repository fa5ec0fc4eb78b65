// Adaptive Metropolis and its convergence diagnostics (infer/sampler.hpp).
#include "swelldem/infer/sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/random.hpp"

namespace swelldem::infer {
namespace {

struct Chain {
  Eigen::MatrixXd z;
  std::vector<double> lp;
  long accepted = 0;
};

// A starting point near `start` with finite density (the start itself when none is found).
Eigen::VectorXd dispersed_start(const LogDensity& f, const Eigen::VectorXd& start, const Eigen::VectorXd& spread,
                                Rng& rng) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    Eigen::VectorXd z = start;
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] += spread[i] * rng.normal();
    if (std::isfinite(f(z))) return z;
  }
  return start;
}

// Cholesky factor of λ · cov (cov given as its running sums), or `fallback` when not positive definite.
Eigen::MatrixXd proposal_factor(const Eigen::MatrixXd& cov, double lambda, const Eigen::MatrixXd& fallback) {
  const Eigen::LLT<Eigen::MatrixXd> llt(lambda * cov);
  return llt.info() == Eigen::Success ? Eigen::MatrixXd(llt.matrixL()) : fallback;
}

// One chain: burn-in with the proposal adapted, then kept samples with it frozen. The proposal is
// λ · C: C the chain's running covariance (after 500 steps; before, the diagonal of 0.1 · spread)
// and λ, from 2.38²/d, moved by a Robbins–Monro step towards an acceptance rate of 0.234
// (Andrieu and Thoms 2008, algorithm 4), so a posterior far narrower than `spread` is found too.
Chain run_chain(const LogDensity& f, Eigen::VectorXd z, const Eigen::VectorXd& spread, const SamplerOptions& o,
                Rng& rng) {
  const Eigen::Index d = z.size();
  double log_lambda = std::log(2.38 * 2.38 / static_cast<double>(d));
  Eigen::MatrixXd cov = (0.1 * spread).array().square().matrix().asDiagonal();
  Eigen::MatrixXd l = proposal_factor(cov, std::exp(log_lambda), cov.llt().matrixL());
  Eigen::VectorXd mean = z;
  Eigen::MatrixXd m2 = Eigen::MatrixXd::Zero(d, d);
  double lp = f(z);
  Chain c;
  c.z.resize(o.samples, d);
  for (int step = 0; step < o.burn_in + o.samples; ++step) {
    Eigen::VectorXd u(d);
    for (Eigen::Index i = 0; i < d; ++i) u[i] = rng.normal();
    const Eigen::VectorXd y = z + l * u;
    const double lq = f(y);
    const double alpha = std::isfinite(lq) ? std::exp(std::min(0.0, lq - lp)) : 0.0;
    const bool accept = rng.uniform() < alpha;
    if (accept) {
      z = y;
      lp = lq;
    }
    if (step < o.burn_in) {
      const double n = step + 2.0;  // Welford's running covariance
      const Eigen::VectorXd delta = z - mean;
      mean += delta / n;
      m2 += delta * (z - mean).transpose();
      log_lambda += (alpha - 0.234) / std::sqrt(step + 1.0);
      if (step >= 500) {
        cov = m2 / (n - 1.0);
        cov.diagonal() += 1e-12 * spread.array().square().matrix();
      }
      if (step % 20 == 0) l = proposal_factor(cov, std::exp(log_lambda), l);
      continue;
    }
    const int k = step - o.burn_in;
    c.z.row(k) = z.transpose();
    c.lp.push_back(lp);
    c.accepted += accept ? 1 : 0;
  }
  return c;
}

// Autocorrelation of a centred series at lag t (biased estimator, as in BDA3).
double autocovariance(const Eigen::VectorXd& x, Eigen::Index t) {
  const Eigen::Index n = x.size();
  return x.head(n - t).dot(x.tail(n - t)) / static_cast<double>(n);
}

}  // namespace

double split_rhat(const Eigen::MatrixXd& draws) {
  const Eigen::Index half = draws.rows() / 2;
  Eigen::MatrixXd split(half, 2 * draws.cols());
  for (Eigen::Index c = 0; c < draws.cols(); ++c) {
    split.col(2 * c) = draws.col(c).head(half);
    split.col(2 * c + 1) = draws.col(c).segment(half, half);
  }
  const double n = static_cast<double>(half), m = static_cast<double>(split.cols());
  const Eigen::RowVectorXd means = split.colwise().mean();
  const double b = n * (means.array() - means.mean()).square().sum() / (m - 1.0);
  double w = 0.0;
  for (Eigen::Index c = 0; c < split.cols(); ++c) w += (split.col(c).array() - means[c]).square().sum() / (n - 1.0);
  w /= m;
  if (!(w > 0)) return b > 0 ? std::numeric_limits<double>::infinity() : 1.0;
  return std::sqrt(((n - 1.0) / n * w + b / n) / w);
}

double effective_sample_size(const Eigen::MatrixXd& draws) {
  const Eigen::Index n = draws.rows(), m = draws.cols();
  double total = 0.0;
  for (Eigen::Index c = 0; c < m; ++c) {
    const Eigen::VectorXd x = draws.col(c).array() - draws.col(c).mean();
    const double var = autocovariance(x, 0);
    if (!(var > 0)) {
      total += static_cast<double>(n);
      continue;
    }
    double tau = -1.0;  // 1 + 2 Σ ρ_t = −1 + 2 Σ over pairs (ρ_2k + ρ_2k+1)
    for (Eigen::Index t = 0; t + 1 < n; t += 2) {
      const double pair = (autocovariance(x, t) + autocovariance(x, t + 1)) / var;
      if (pair <= 0) break;
      tau += 2.0 * pair;
    }
    total += static_cast<double>(n) / std::max(tau, 1.0 / std::log10(static_cast<double>(n)));
  }
  return total;
}

PosteriorSamples sample_posterior(const LogDensity& f, const Eigen::VectorXd& start, const Eigen::VectorXd& spread,
                                  const SamplerOptions& o) {
  if (!std::isfinite(f(start))) throw NumericalError("posterior sampler: the log-density is not finite at the start");
  if (o.chains < 2 || o.samples < 10 || o.burn_in < 600)
    throw InputError("posterior sampler: needs at least 2 chains, 600 burn-in steps and 10 samples per chain");
  Rng rng(o.seed);
  const Eigen::Index d = start.size();
  PosteriorSamples out;
  out.chains = o.chains;
  out.z.resize(static_cast<Eigen::Index>(o.chains) * o.samples, d);
  long accepted = 0;
  std::vector<Chain> chains;
  for (int c = 0; c < o.chains; ++c) {
    chains.push_back(run_chain(f, dispersed_start(f, start, spread, rng), spread, o, rng));
    out.z.middleRows(static_cast<Eigen::Index>(c) * o.samples, o.samples) = chains.back().z;
    out.log_density.insert(out.log_density.end(), chains.back().lp.begin(), chains.back().lp.end());
    accepted += chains.back().accepted;
  }
  out.acceptance = static_cast<double>(accepted) / static_cast<double>(out.z.rows());
  for (Eigen::Index i = 0; i < d; ++i) {
    Eigen::MatrixXd draws(o.samples, o.chains);
    for (int c = 0; c < o.chains; ++c) draws.col(c) = chains[static_cast<std::size_t>(c)].z.col(i);
    out.rhat.push_back(split_rhat(draws));
    out.ess.push_back(effective_sample_size(draws));
  }
  return out;
}

}  // namespace swelldem::infer
