// The two-particle stand-in for the DEM (infer/forward_model.hpp).
#include <cmath>
#include <numbers>

#include "swelldem/infer/forward_model.hpp"
#include "swelldem/model1d.hpp"
#include "swelldem/random.hpp"

namespace swelldem::infer {

TwoParticleModel::TwoParticleModel(double p, double scatter_sd, double x_end, int points, std::uint64_t seed,
                                   double stiffness_scale)
    : p_(p), scatter_sd_(scatter_sd), x_end_(x_end), stiffness_scale_(stiffness_scale), seed_(seed) {
  for (int k = 0; k <= points; ++k) grid_.push_back(x_end * k / points);
}

Eigen::VectorXd TwoParticleModel::mean_curve(const SofteningLaw& law) const {
  Model1dParams mp;
  mp.K0 = law.k0 * stiffness_scale_;
  mp.beta_K = law.beta_k;
  mp.gamma_K = law.gamma_k;
  mp.p = p_;
  const Model1d model(mp);
  Eigen::VectorXd c(static_cast<Eigen::Index>(grid_.size()));
  for (std::size_t k = 0; k < grid_.size(); ++k) c[static_cast<Eigen::Index>(k)] = model.eps_n(grid_[k]);  // eq. 6
  return c;
}

Eigen::MatrixXd TwoParticleModel::scatter_covariance() const {
  const auto g = static_cast<Eigen::Index>(grid_.size());
  Eigen::VectorXd phi1(g), phi2(g);
  for (Eigen::Index k = 0; k < g; ++k) {
    phi1[k] = std::sin(std::numbers::pi * grid_[static_cast<std::size_t>(k)] / x_end_);
    phi2[k] = std::sin(2.0 * std::numbers::pi * grid_[static_cast<std::size_t>(k)] / x_end_);
  }
  return scatter_sd_ * scatter_sd_ * (phi1 * phi1.transpose() + phi2 * phi2.transpose());
}

std::vector<std::optional<Eigen::VectorXd>> TwoParticleModel::curves(const std::vector<ForwardRun>& runs) {
  std::vector<std::optional<Eigen::VectorXd>> out;
  for (const auto& r : runs) {
    Rng rng(seed_ + static_cast<std::uint64_t>(r.packing));
    const double a1 = rng.normal(), a2 = rng.normal();
    Eigen::VectorXd c = mean_curve(r.law);
    for (std::size_t k = 0; k < grid_.size(); ++k) {
      const double u = std::numbers::pi * grid_[k] / x_end_;
      c[static_cast<Eigen::Index>(k)] += scatter_sd_ * (a1 * std::sin(u) + a2 * std::sin(2.0 * u));
    }
    out.emplace_back(std::move(c));
    ++runs_;
  }
  return out;
}

}  // namespace swelldem::infer
