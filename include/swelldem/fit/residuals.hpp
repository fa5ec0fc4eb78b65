// fit/residuals.hpp — eq. 2 and the residuals the stiffness fit gives Ceres.
//
// One place for the model and its residual functors, so the two-stage and the
// global problem, the bounds check and the per-test results all evaluate the
// same eq. 2 in the same scaled units (k0 = p0 · k_scale, which keeps the
// parameter blocks of order one). The functors are templates Ceres
// differentiates automatically; this header needs no Ceres to be read.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace swelldem::fit::detail {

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

}  // namespace swelldem::fit::detail
