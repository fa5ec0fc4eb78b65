// Tempered sequential Monte Carlo (infer/tempered_smc.hpp).
#include "swelldem/infer/tempered_smc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "swelldem/error.hpp"
#include "swelldem/random.hpp"

namespace swelldem::infer {
namespace {

struct Population {
  Eigen::MatrixXd z;       // N × d
  Eigen::VectorXd ll;      // log-likelihood of each particle
  double acceptance = 0.0;
};

// Normalised weights exp(δ · ll − max), zero where ll = -inf.
Eigen::VectorXd incremental_weights(const Eigen::VectorXd& ll, double delta) {
  const double top = ll.maxCoeff();
  Eigen::VectorXd w(ll.size());
  for (Eigen::Index i = 0; i < ll.size(); ++i) w[i] = std::isfinite(ll[i]) ? std::exp(delta * (ll[i] - top)) : 0.0;
  return w / w.sum();
}

double effective_size(const Eigen::VectorXd& w) { return 1.0 / w.squaredNorm(); }

// The next temperature: the largest φ' ≤ 1 whose incremental weights keep ess_fraction · N, by bisection.
double next_temperature(const Eigen::VectorXd& ll, double phi, double ess_fraction) {
  const double target = ess_fraction * static_cast<double>(ll.size());
  if (effective_size(incremental_weights(ll, 1.0 - phi)) >= target) return 1.0;
  double lo = 0.0, hi = 1.0 - phi;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (effective_size(incremental_weights(ll, mid)) >= target ? lo : hi) = mid;
  }
  return phi + std::max(lo, 1e-12);
}

// The proposal's Cholesky factor: (2.38²/d) times the particles' covariance, plus a small ridge.
Eigen::MatrixXd proposal_factor(const Eigen::MatrixXd& z, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const Eigen::MatrixXd centred = z.rowwise() - z.colwise().mean();
  Eigen::MatrixXd cov = centred.transpose() * centred / static_cast<double>(z.rows() - 1);
  cov.diagonal() += (1e-10 * (hi - lo)).array().square().matrix();
  return Eigen::LLT<Eigen::MatrixXd>(2.38 * 2.38 / static_cast<double>(z.cols()) * cov).matrixL();
}

// One Metropolis step of every particle at temperature φ; returns the share accepted.
double move_once(Population& pop, const LogDensity& f, double phi, const Eigen::MatrixXd& l,
                 const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Rng& rng) {
  const Eigen::Index d = pop.z.cols();
  long accepted = 0;
  for (Eigen::Index i = 0; i < pop.z.rows(); ++i) {
    Eigen::VectorXd u(d);
    for (Eigen::Index j = 0; j < d; ++j) u[j] = rng.normal();
    const Eigen::VectorXd y = pop.z.row(i).transpose() + l * u;
    const bool inside = (y.array() >= lo.array()).all() && (y.array() <= hi.array()).all();
    const double ly = inside ? f(y) : -std::numeric_limits<double>::infinity();
    const double log_alpha = std::isfinite(ly) ? phi * (ly - pop.ll[i]) : -std::numeric_limits<double>::infinity();
    if (std::log(1.0 - rng.uniform()) < log_alpha) {
      pop.z.row(i) = y.transpose();
      pop.ll[i] = ly;
      ++accepted;
    }
  }
  return static_cast<double>(accepted) / static_cast<double>(pop.z.rows());
}

// Resampled to equal weights, then moved until nine in ten particles have moved at least once.
void resample_and_move(Population& pop, const Eigen::VectorXd& w, const LogDensity& f, double phi,
                       const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const SmcOptions& o, Rng& rng) {
  const std::vector<int> pick = systematic_resample(w, rng.uniform());
  Population next{Eigen::MatrixXd(pop.z.rows(), pop.z.cols()), Eigen::VectorXd(pop.z.rows()), 0.0};
  for (std::size_t i = 0; i < pick.size(); ++i) {
    next.z.row(static_cast<Eigen::Index>(i)) = pop.z.row(pick[i]);
    next.ll[static_cast<Eigen::Index>(i)] = pop.ll[pick[i]];
  }
  const Eigen::MatrixXd l = proposal_factor(next.z, lo, hi);
  double stay = 1.0;
  int moves = 0;
  while (moves < std::max(o.max_moves, 1) && (moves < 2 || stay > 0.1)) {
    next.acceptance = move_once(next, f, phi, l, lo, hi, rng);
    stay *= 1.0 - next.acceptance;
    ++moves;
  }
  pop = std::move(next);
}

}  // namespace

std::vector<int> systematic_resample(const Eigen::VectorXd& w, double u) {
  const auto n = static_cast<int>(w.size());
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(n));
  double cumulative = w[0];
  int i = 0;
  for (int k = 0; k < n; ++k) {
    const double point = (k + u) / n;
    while (point > cumulative && i + 1 < n) cumulative += w[++i];
    out.push_back(i);
  }
  return out;
}

PosteriorSamples tempered_smc(const LogDensity& f, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                              const SmcOptions& o) {
  if (o.particles < 100 || !(o.ess_fraction > 0 && o.ess_fraction < 1))
    throw InputError("tempered SMC: needs at least 100 particles and an ESS fraction in (0, 1)");
  Rng rng(o.seed);
  const Eigen::Index d = lo.size();
  Population pop{Eigen::MatrixXd(o.particles, d), Eigen::VectorXd(o.particles), 0.0};
  for (Eigen::Index i = 0; i < pop.z.rows(); ++i) {
    for (Eigen::Index j = 0; j < d; ++j) pop.z(i, j) = rng.uniform(lo[j], hi[j]);
    pop.ll[i] = f(pop.z.row(i).transpose());
  }
  if (!pop.ll.array().isFinite().any()) throw NumericalError("tempered SMC: the likelihood is zero at every prior draw");
  for (double phi = 0.0; phi < 1.0;) {
    const double next = next_temperature(pop.ll, phi, o.ess_fraction);
    resample_and_move(pop, incremental_weights(pop.ll, next - phi), f, next, lo, hi, o, rng);
    phi = next;
  }
  PosteriorSamples out;
  out.z = pop.z;
  out.log_density.assign(pop.ll.data(), pop.ll.data() + pop.ll.size());
  out.chains = 1;
  out.acceptance = pop.acceptance;
  return out;
}

}  // namespace swelldem::infer
