// The log-posterior (infer/posterior.hpp).
#include "swelldem/infer/posterior.hpp"

#include <limits>

namespace swelldem::infer {

SofteningLaw law_of(const ParameterValues& v) { return SofteningLaw(v[0], v[1], v[2]); }

double Posterior::log_density(const Eigen::VectorXd& z) const {
  if (!parameters.inside(z)) return -std::numeric_limits<double>::infinity();
  const ParameterValues v = parameters.values(z);
  const SofteningLaw law = law_of(v);
  double lp = compression ? compression->log_density(law) : 0.0;
  for (const auto& c : curves) lp += c.likelihood.log_density(c.predict(v), v[3]);
  return lp;
}

}  // namespace swelldem::infer
