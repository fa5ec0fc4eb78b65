// infer/emulator.hpp — a Gaussian-process emulator of the ensemble-mean curve over the parameters.
//
// A DEM member run costs seconds to minutes; a posterior needs 10⁵ evaluations. The emulator
// learns the map z → mean curve on the x grid from the design's runs: the mean curves of the
// design points (each the mean of m members, different packings) are reduced to their first
// principal components (centred; as many as hold 99.9 % of the variance between design points, at
// most 6), and each component's score gets its own Gaussian process over z scaled to the unit box:
// zero mean, squared-exponential kernel with one length scale per parameter, and as its noise
// the packing scatter of a mean of m members projected on the component, u_kᵀ Σ u_k / m — known,
// not fitted, so the emulator does not chase the packings' scatter. The signal variance and
// length scales maximise the marginal likelihood (Rasmussen and Williams 2006, eq. 5.8; gradient
// eq. 5.9) with a weak log-normal prior on each length scale (median 0.5, sd 1.5 in ln) that keeps
// a component the design cannot resolve smooth; Ceres' line-search solver does the search.
// A prediction is the mean curve and its covariance (the components' GP variances, plus the
// covariance of what the dropped components left in the design means), which the curve
// likelihood adds to the packing scatter. leave_one_out() gives, for every design point, the
// prediction of a GP trained without it (eq. 5.12), the emulator's error at held-out runs.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "swelldem/infer/curve_likelihood.hpp"

namespace swelldem::infer {

struct GpComponent {
  Eigen::VectorXd length;   // per coordinate, unit box
  double signal = 1.0;      // variance
  Eigen::VectorXd noise;    // per design point, fixed
  Eigen::VectorXd alpha;    // K⁻¹ y
  Eigen::MatrixXd k_inv;    // K⁻¹
  double log_marginal = 0;
};

class CurveEmulator {
 public:
  // z: D × d design points; means: D × G their mean curves; members: runs behind each mean;
  // scatter: the packing-scatter covariance (G × G); [lo, hi]: the box that scales z.
  CurveEmulator(const Eigen::MatrixXd& z, const Eigen::MatrixXd& means, const std::vector<int>& members,
                const Eigen::MatrixXd& scatter, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);
  CurvePrediction predict(const Eigen::VectorXd& z) const;  // mean curve and the covariance of the mean
  Eigen::MatrixXd leave_one_out() const;                    // D × G
  int components() const { return static_cast<int>(gps_.size()); }
  const std::vector<GpComponent>& gps() const { return gps_; }

 private:
  Eigen::VectorXd unit(const Eigen::VectorXd& z) const;
  Eigen::VectorXd lo_, hi_;
  Eigen::MatrixXd x_;           // design in the unit box
  Eigen::VectorXd centre_;      // mean of the design means
  Eigen::MatrixXd basis_;       // G × K
  Eigen::MatrixXd scores_;      // D × K
  Eigen::MatrixXd residual_;    // G × G: covariance of what the kept components miss
  std::vector<GpComponent> gps_;
};

// RMS over points and grid of (a − b), for held-out errors.
double rms_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace swelldem::infer
