// infer/curve_likelihood.hpp — the likelihood of one measured oedometer curve as one lab sample.
//
// A measured curve is one packing swelled once. Given the parameters θ = (k0, beta_k, gamma_k) its
// expected curve is the ensemble mean μ_θ(x) over packings, and it lies off that mean by the
// packing scatter (covariance Σ over x, packing_scatter.hpp) plus the measurement's own noise σ,
// independent from point to point. With τ mapping each measured time to x by eq. 3,
// x_i = x_max (1 − e^(−t_i/τ)), and W the matrix of linear interpolation from the model's x grid
// to the x_i, the measured values d are one draw of
//   d ~ N(W μ_θ, W (Σ + V_θ) Wᵀ + B + (σ² + σ_floor²) I),
// where V_θ is the uncertainty of μ_θ itself (the emulator's, or 0 for an exact model) and
// σ_floor = 1e-4 in Δh/h0 keeps the matrix positive definite when σ = 0 and several points fall
// between two grid points. B is what the grid does not resolve: between two grid points one
// packing's curve is not the straight line W draws (rearrangements move it in steps), so a point
// at the fraction a of the interval [x_k, x_k+1] deviates from that line like a Brownian bridge
// pinned at both ends, whose increment over the interval has the variance the prediction's
// covariance C gives the increment, s_k² = C_kk + C_k+1,k+1 − 2 C_k,k+1:
//   B_ij = a_i (1 − a_j) s_k²  for points i, j of the same interval with a_i ≤ a_j, 0 otherwise.
// Without B, a measured curve's steps between grid points, judged against σ alone, make the
// likelihood in τ rugged (τ slides them across the grid points), with modes a sampler cannot leave. A point beyond the grid's last x takes the last grid value (the grid
// ends at x_end_fraction · x_max, so this is the last percent of the swelling). Not modelled:
// an error in the force or in x_max, a drift of the logger, a τ that differs along the curve.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "swelldem/compare/compare.hpp"

namespace swelldem::infer {

inline constexpr double kNoiseFloor = 1e-4;

// The model's side at θ on its grid: the mean curve and the covariance of one sample around it.
struct CurvePrediction {
  Eigen::VectorXd mean;        // on the grid
  Eigen::MatrixXd covariance;  // scatter + the mean's own uncertainty, G × G
};

class CurveLikelihood {
 public:
  // `grid`: the model's x, increasing, from 0; x_max: eq. 3's asymptote; noise_sd: σ.
  CurveLikelihood(MeasuredCurve measured, std::vector<double> grid, double x_max, double noise_sd);
  // The x of each measured point under τ (s; ignored for a curve on an x axis).
  std::vector<double> measured_x(double tau) const;
  // W for those x: rows of linear-interpolation weights on the grid.
  Eigen::MatrixXd interpolation(const std::vector<double>& x) const;
  // B for those x under the prediction's covariance `cov` (the bridge between grid points, above).
  Eigen::MatrixXd between_grid_points(const std::vector<double>& x, const Eigen::MatrixXd& cov) const;
  // ln N(d; W mean, W cov Wᵀ + B + (σ² + σ_floor²) I); -inf when that matrix is not positive definite.
  double log_density(const CurvePrediction& at_theta, double tau) const;
  const MeasuredCurve& measured() const { return measured_; }
  const std::vector<double>& grid() const { return grid_; }
  double noise_sd() const { return noise_sd_; }

 private:
  MeasuredCurve measured_;
  std::vector<double> grid_;
  double x_max_, noise_sd_;
  Eigen::VectorXd d_;
};

}  // namespace swelldem::infer
