// The principal-component Gaussian-process emulator (infer/emulator.hpp).
#include "swelldem/infer/emulator.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>

#include "swelldem/error.hpp"

namespace swelldem::infer {
namespace {

constexpr double kLengthPriorMedian = 0.5, kLengthPriorSd = 1.5;

Eigen::MatrixXd kernel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXd& length,
                       double signal) {
  Eigen::MatrixXd k(a.rows(), b.rows());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < b.rows(); ++j)
      k(i, j) = signal * std::exp(-0.5 * ((a.row(i) - b.row(j)).transpose().cwiseQuotient(length)).squaredNorm());
  return k;
}

// −(log marginal likelihood + log prior of the length scales) and its gradient in
// θ = (ln signal, ln l_1 … ln l_d); eqs. 5.8, 5.9 of Rasmussen and Williams.
class NegativeLogMarginal final : public ceres::FirstOrderFunction {
 public:
  NegativeLogMarginal(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& noise)
      : x_(x), y_(y), noise_(noise) {}
  int NumParameters() const override { return static_cast<int>(x_.cols()) + 1; }
  bool Evaluate(const double* theta, double* cost, double* gradient) const override {
    const Eigen::Index d = x_.cols(), n = x_.rows();
    const double signal = std::exp(theta[0]);
    Eigen::VectorXd length(d);
    for (Eigen::Index j = 0; j < d; ++j) length[j] = std::exp(theta[j + 1]);
    if (!std::isfinite(signal) || !length.allFinite()) return false;
    const Eigen::MatrixXd kf = kernel(x_, x_, length, signal);
    Eigen::MatrixXd k = kf;
    k.diagonal() += noise_;
    const Eigen::LLT<Eigen::MatrixXd> llt(k);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::VectorXd alpha = llt.solve(y_);
    const Eigen::MatrixXd l = llt.matrixL();
    double c = 0.5 * y_.dot(alpha) + l.diagonal().array().log().sum();
    for (Eigen::Index j = 0; j < d; ++j) {
      const double u = (theta[j + 1] - std::log(kLengthPriorMedian)) / kLengthPriorSd;
      c += 0.5 * u * u;
    }
    *cost = c;
    if (gradient == nullptr) return true;
    const Eigen::MatrixXd inner = alpha * alpha.transpose() - llt.solve(Eigen::MatrixXd::Identity(n, n));
    gradient[0] = -0.5 * (inner.cwiseProduct(kf)).sum();
    for (Eigen::Index j = 0; j < d; ++j) {
      Eigen::MatrixXd dk(n, n);
      for (Eigen::Index a = 0; a < n; ++a)
        for (Eigen::Index b = 0; b < n; ++b) {
          const double delta = (x_(a, j) - x_(b, j)) / length[j];
          dk(a, b) = kf(a, b) * delta * delta;
        }
      gradient[j + 1] = -0.5 * (inner.cwiseProduct(dk)).sum() +
                        (theta[j + 1] - std::log(kLengthPriorMedian)) / (kLengthPriorSd * kLengthPriorSd);
    }
    return true;
  }

 private:
  Eigen::MatrixXd x_;
  Eigen::VectorXd y_, noise_;
};

// The hyperparameters of one component by the best of two starts, and the matrices a prediction needs.
GpComponent train_component(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& noise) {
  const Eigen::Index d = x.cols();
  const double var = std::max(y.squaredNorm() / static_cast<double>(y.size()), 1e-30);
  std::vector<double> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (double l0 : {0.3, 1.0}) {
    std::vector<double> theta(static_cast<std::size_t>(d) + 1, std::log(l0));
    theta[0] = std::log(var);
    ceres::GradientProblem problem(new NegativeLogMarginal(x, y, noise));
    ceres::GradientProblemSolver::Options options;
    options.max_num_iterations = 200;
    options.logging_type = ceres::SILENT;
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(options, problem, theta.data(), &summary);
    if (summary.final_cost < best_cost) {
      best_cost = summary.final_cost;
      best = theta;
    }
  }
  if (best.empty()) throw NumericalError("emulator: no hyperparameters give a positive-definite covariance");
  GpComponent g;
  g.signal = std::exp(best[0]);
  g.length.resize(d);
  for (Eigen::Index j = 0; j < d; ++j) g.length[j] = std::exp(best[static_cast<std::size_t>(j) + 1]);
  g.noise = noise;
  Eigen::MatrixXd k = kernel(x, x, g.length, g.signal);
  k.diagonal() += noise;
  const Eigen::LLT<Eigen::MatrixXd> llt(k);
  g.alpha = llt.solve(y);
  g.k_inv = llt.solve(Eigen::MatrixXd::Identity(x.rows(), x.rows()));
  g.log_marginal = -best_cost;
  return g;
}

}  // namespace

CurveEmulator::CurveEmulator(const Eigen::MatrixXd& z, const Eigen::MatrixXd& means, const std::vector<int>& members,
                             const Eigen::MatrixXd& scatter, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi)
    : lo_(lo), hi_(hi) {
  const Eigen::Index n = z.rows();
  if (n < 3 || means.rows() != n || static_cast<Eigen::Index>(members.size()) != n)
    throw InputError("emulator: needs at least 3 design points, each with its mean curve and member count");
  x_.resize(n, z.cols());
  for (Eigen::Index i = 0; i < n; ++i) x_.row(i) = unit(z.row(i).transpose()).transpose();
  centre_ = means.colwise().mean().transpose();
  const Eigen::MatrixXd centred = means.rowwise() - centre_.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(centred.transpose() * centred);
  const Eigen::VectorXd values = eig.eigenvalues().reverse();  // largest first
  const double total = values.sum();
  Eigen::Index k = 0;
  for (double kept = 0; k < std::min<Eigen::Index>(6, values.size()) && (kept < 0.999 * total || k == 0); ++k)
    kept += values[k];
  basis_ = eig.eigenvectors().rowwise().reverse().leftCols(k);
  scores_ = centred * basis_;
  const Eigen::MatrixXd missed = centred - scores_ * basis_.transpose();
  residual_ = missed.transpose() * missed / static_cast<double>(n);
  for (Eigen::Index c = 0; c < k; ++c) {
    const double per_run = basis_.col(c).dot(scatter * basis_.col(c));
    Eigen::VectorXd noise(n);
    for (Eigen::Index i = 0; i < n; ++i) noise[i] = std::max(per_run, 1e-14) / members[static_cast<std::size_t>(i)];
    gps_.push_back(train_component(x_, scores_.col(c), noise));
  }
}

Eigen::VectorXd CurveEmulator::unit(const Eigen::VectorXd& z) const {
  return (z - lo_).cwiseQuotient(hi_ - lo_);
}

CurvePrediction CurveEmulator::predict(const Eigen::VectorXd& z) const {
  const Eigen::MatrixXd u = unit(z).transpose();
  CurvePrediction p{centre_, residual_};
  for (std::size_t c = 0; c < gps_.size(); ++c) {
    const auto& g = gps_[c];
    const Eigen::RowVectorXd ks = kernel(u, x_, g.length, g.signal);
    const double mean = ks.dot(g.alpha);
    const double var = std::max(0.0, g.signal - ks.dot(g.k_inv * ks.transpose()));
    const auto col = basis_.col(static_cast<Eigen::Index>(c));
    p.mean += mean * col;
    p.covariance += var * col * col.transpose();
  }
  return p;
}

Eigen::MatrixXd CurveEmulator::leave_one_out() const {
  Eigen::MatrixXd out = centre_.transpose().replicate(x_.rows(), 1);
  for (std::size_t c = 0; c < gps_.size(); ++c) {
    const auto& g = gps_[c];
    const auto col = basis_.col(static_cast<Eigen::Index>(c));
    for (Eigen::Index i = 0; i < x_.rows(); ++i) {
      const double mean = scores_(i, static_cast<Eigen::Index>(c)) - g.alpha[i] / g.k_inv(i, i);  // eq. 5.12
      out.row(i) += mean * col.transpose();
    }
  }
  return out;
}

double rms_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size()));
}

}  // namespace swelldem::infer
