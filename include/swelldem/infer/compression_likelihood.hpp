// infer/compression_likelihood.hpp — what the single-particle compression tests say about (k0, beta_k, gamma_k).
//
// The tests enter the posterior as their own likelihood over all three parameters of eq. 2, not as
// the Gaussian of a fit made with beta_k fixed: tests that stop at x ≈ 0.18 constrain a ridge in
// (k0, beta_k, gamma_k), and a fit at one beta_k is a point of that ridge whose interval is
// conditional on it. Each water-content group g (n_g tests) gives its mean stiffness m_g and the
// standard error s_g = sd_g / √n_g; the group mean's deviation from eq. 2 at x_g, in standard
// errors, t_g = (m_g − k(x_g)) / s_g, follows Student's t with n_g − 1 degrees of freedom (a normal
// mean whose variance is estimated from the same n_g tests: the unknown variance integrated out
// under its reference prior). So
//   ln L(k0, beta_k, gamma_k) = Σ_g −(n_g / 2) ln(1 + t_g² / (n_g − 1))          (eq. 2 in k(x_g))
// up to a constant. With ten tests per group this is close to the Gaussian Σ −t_g²/2 but has
// heavier tails, which keeps the intervals honest when each s_g comes from a handful of tests.
// It ignores correlation between groups (each test is one particle, tested once).
#pragma once

#include <vector>

#include "swelldem/fit/compression.hpp"
#include "swelldem/material.hpp"

namespace swelldem::infer {

struct CompressionLikelihood {
  std::vector<double> x, mean, se;  // per group: water content, mean stiffness (N/m²), standard error
  std::vector<int> count;           // tests per group (≥ 2)
  double log_density(const SofteningLaw& law) const;
};

// From the groups of the data (the tests kept by the reader). Refuses (InputError naming the
// water-content column) a group with fewer than two tests or no scatter, whose standard error is unknown.
CompressionLikelihood compression_likelihood(const fit::CompressionData& data);

}  // namespace swelldem::infer
