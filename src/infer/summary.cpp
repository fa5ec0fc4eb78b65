// Posterior summaries and the predictive band (infer/summary.hpp).
#include "swelldem/infer/summary.hpp"

#include <algorithm>
#include <cmath>

namespace swelldem::infer {

double sample_quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(at);
  const double f = at - static_cast<double>(k);
  return k + 1 < v.size() ? (1 - f) * v[k] + f * v[k + 1] : v[k];
}

std::vector<ParameterSummary> summarise(const PosteriorSamples& s, const ParameterSet& p) {
  std::vector<ParameterSummary> out;
  for (int i = 0; i < p.dimension(); ++i) {
    const Prior& prior = p.free[static_cast<std::size_t>(i)];
    std::vector<double> v;
    double sum = 0, sum2 = 0, zsum = 0, zsum2 = 0;
    for (Eigen::Index k = 0; k < s.z.rows(); ++k) {
      const double z = s.z(k, i), x = prior.from_z(z);
      v.push_back(x);
      sum += x;
      sum2 += x * x;
      zsum += z;
      zsum2 += z * z;
    }
    const double n = static_cast<double>(v.size());
    ParameterSummary ps;
    ps.name = prior.name;
    ps.mean = sum / n;
    ps.sd = std::sqrt(std::max(0.0, (sum2 - n * ps.mean * ps.mean) / (n - 1)));
    ps.lo = sample_quantile(v, 0.025);
    ps.hi = sample_quantile(v, 0.975);
    const double zmean = zsum / n, zsd = std::sqrt(std::max(0.0, (zsum2 - n * zmean * zmean) / (n - 1)));
    ps.sd_ratio = zsd / ((prior.z_hi() - prior.z_lo()) / std::sqrt(12.0));
    out.push_back(ps);
  }
  return out;
}

Eigen::MatrixXd correlations(const PosteriorSamples& s) {
  const Eigen::MatrixXd c = s.z.rowwise() - s.z.colwise().mean();
  const Eigen::MatrixXd cov = c.transpose() * c / static_cast<double>(s.z.rows() - 1);
  const Eigen::VectorXd sd = cov.diagonal().cwiseSqrt();
  Eigen::MatrixXd r = cov.array() / (sd * sd.transpose()).array();
  for (Eigen::Index i = 0; i < r.rows(); ++i)
    for (Eigen::Index j = 0; j < r.cols(); ++j)
      if (!std::isfinite(r(i, j))) r(i, j) = i == j ? 1.0 : 0.0;
  return r;
}

PredictiveBand predictive_band(const InferenceResult& r, std::size_t curve, double noise_sd, int draws) {
  const auto& grid = r.curves[curve].grid;
  const auto g = static_cast<Eigen::Index>(grid.size());
  Eigen::VectorXd m1 = Eigen::VectorXd::Zero(g), m2 = Eigen::VectorXd::Zero(g), own = Eigen::VectorXd::Zero(g);
  for (int k = 0; k < draws; ++k) {
    const Eigen::Index row = (2 * k + 1) * r.joint.z.rows() / (2 * draws);
    const CurvePrediction p = r.predict(curve, r.parameters.values(r.joint.z.row(row).transpose()));
    m1 += p.mean;
    m2 += p.mean.cwiseProduct(p.mean);
    own += p.covariance.diagonal();
  }
  m1 /= draws;
  const Eigen::VectorXd var = (m2 / draws - m1.cwiseProduct(m1)).cwiseMax(0.0) + own / draws +
                              Eigen::VectorXd::Constant(g, noise_sd * noise_sd);
  PredictiveBand b;
  b.x = grid;
  for (Eigen::Index k = 0; k < g; ++k) {
    const double sd = std::sqrt(var[k]);
    b.mean.push_back(m1[k]);
    b.sd.push_back(sd);
    b.lo.push_back(m1[k] - 1.96 * sd);
    b.hi.push_back(m1[k] + 1.96 * sd);
  }
  return b;
}

double tau_median(const InferenceResult& r) {
  const int i = r.parameters.index("tau");
  if (i < 0) return r.parameters.tau;
  std::vector<double> v;
  for (Eigen::Index k = 0; k < r.joint.z.rows(); ++k) v.push_back(r.parameters.free[static_cast<std::size_t>(i)].from_z(r.joint.z(k, i)));
  return sample_quantile(v, 0.5);
}

}  // namespace swelldem::infer
