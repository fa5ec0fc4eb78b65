// infer/forward_model.hpp — what an inverse calibration asks of a model: the curve of one packing at θ.
//
// The inference needs curves Δh/h0 on a fixed x grid for parameter points θ = (k0, beta_k, gamma_k)
// and packings j (a lab sample is one packing; the mean over packings is the expected curve). τ
// is not an input: it only maps measured time to x (eq. 3). The DEM is one such model
// (workflow/infer.hpp runs its members over ranks and threads); the two-particle model of eq. 6
// with a synthetic packing scatter is another, whose exact posterior can be computed on a grid, so
// the sampler, the emulator and the whole algorithm can be checked against it. Runs come in a
// batch, so a model can spread them; a run a guard stopped returns no curve.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "swelldem/material.hpp"

namespace swelldem::infer {

struct ForwardRun {
  SofteningLaw law{1.0, 1.0, 0.0};
  int packing = 0;
  std::optional<double> mu;  // the particles' friction when inferred; none: the model's own
};

class ForwardModel {
 public:
  virtual ~ForwardModel() = default;
  virtual const std::vector<double>& grid() const = 0;  // x, increasing, from 0
  // One curve on grid() per run, in order; nullopt for a run stopped by a stability guard.
  virtual std::vector<std::optional<Eigen::VectorXd>> curves(const std::vector<ForwardRun>& runs) = 0;
};

// eq. 6 (which has no friction: a run's mu is ignored) with stiffness K0 = k0 · stiffness_scale and stress p, plus packing j's smooth deviation
// s (a_j1 φ1(x) + a_j2 φ2(x)), φ_m(x) = sin(m π x / x_end), a_jm ~ N(0, 1) from Rng(seed + j):
// the packings' mean is eq. 6, their covariance over x is s² (φ1 φ1ᵀ + φ2 φ2ᵀ), known exactly.
class TwoParticleModel final : public ForwardModel {
 public:
  TwoParticleModel(double p, double scatter_sd, double x_end, int points, std::uint64_t seed = 1,
                   double stiffness_scale = 1.0);
  const std::vector<double>& grid() const override { return grid_; }
  std::vector<std::optional<Eigen::VectorXd>> curves(const std::vector<ForwardRun>& runs) override;
  Eigen::VectorXd mean_curve(const SofteningLaw& law) const;  // eq. 6 on the grid
  Eigen::MatrixXd scatter_covariance() const;                 // s² (φ1 φ1ᵀ + φ2 φ2ᵀ)
  long runs() const { return runs_; }

 private:
  double p_, scatter_sd_, x_end_, stiffness_scale_;
  std::uint64_t seed_;
  std::vector<double> grid_;
  long runs_ = 0;
};

}  // namespace swelldem::infer
