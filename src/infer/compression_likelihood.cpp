// The compression tests' likelihood over (k0, beta_k, gamma_k) (infer/compression_likelihood.hpp).
#include "swelldem/infer/compression_likelihood.hpp"

#include <cmath>

#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem::infer {

double CompressionLikelihood::log_density(const SofteningLaw& law) const {
  double sum = 0.0;
  for (std::size_t g = 0; g < x.size(); ++g) {
    const double t = (mean[g] - law.stiffness(x[g])) / se[g];  // eq. 2 at the group's water content
    const double n = count[g];
    sum -= 0.5 * n * std::log1p(t * t / (n - 1.0));
  }
  return sum;
}

CompressionLikelihood compression_likelihood(const fit::CompressionData& data) {
  CompressionLikelihood l;
  for (const auto& g : data.groups) {
    if (g.count < 2 || !(g.se > 0))
      throw InputError(data.water_column,
                       fmt::format("the group at x = {:.4g} has {} test(s) and no scatter: its standard error, which "
                                   "the likelihood needs, is unknown (at least two differing tests per water content)",
                                   g.x, g.count));
    l.x.push_back(g.x);
    l.mean.push_back(g.mean);
    l.se.push_back(g.se);
    l.count.push_back(static_cast<int>(g.count));
  }
  if (l.x.empty()) throw InputError(data.water_column, "no group of compression tests");
  return l;
}

}  // namespace swelldem::infer
