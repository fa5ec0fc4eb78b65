// infer/prior.hpp — the priors of an inverse calibration, and the coordinates it samples in.
//
// Each inferred parameter has a broad prior that is uniform in one coordinate z: z = ln v for a
// log-uniform prior (a scale parameter such as k0, beta_k or tau, whose order of magnitude is what
// is unknown), z = v for a uniform one (gamma_k). The sampler and the emulator work in z, where
// every prior is a box: the prior's log-density is a constant inside the box and -inf outside, so
// a parameter the data do not inform keeps a flat marginal in z, which a test can check exactly.
// A parameter not inferred is fixed at a value (ParameterSet::fixed).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace swelldem::infer {

enum class Scale { uniform, log_uniform };

struct Prior {
  std::string name;
  Scale scale = Scale::uniform;
  double lo = 0.0, hi = 1.0;   // bounds of v (lo > 0 for log_uniform)

  double to_z(double v) const;   // ln v or v
  double from_z(double z) const;
  double z_lo() const { return to_z(lo); }
  double z_hi() const { return to_z(hi); }
  bool inside_z(double z) const { return z >= z_lo() && z <= z_hi(); }
  std::string describe() const;  // "log-uniform on [0.001, 1]"
};

// Validates the bounds (finite, lo < hi, lo > 0 for log-uniform); throws InputError naming the parameter.
Prior make_prior(std::string name, Scale scale, double lo, double hi);

// The names a posterior can be asked for, in their order: k0, beta_k, gamma_k, tau, mu.
const std::vector<std::string>& inferable_names();

// The full vector of values, in inferable_names() order: (k0, beta_k, gamma_k, tau, mu).
using ParameterValues = Eigen::Matrix<double, 5, 1>;

// The parameters of eq. 2 and eq. 3 and the particles' friction mu: those inferred, with their
// priors, and the values of the others.
struct ParameterSet {
  std::vector<Prior> free;                        // in inferable_names() order
  double k0 = 0, beta_k = 0, gamma_k = 0, tau = 0;  // values of the fixed ones (and starting values)
  double mu = 0;                                  // (0: the model's own friction, when not inferred)

  int index(const std::string& name) const;     // position in `free`, -1 when fixed
  int dimension() const { return static_cast<int>(free.size()); }
  // The full vector (k0, beta_k, gamma_k, tau, mu) at a point z of the free ones.
  ParameterValues values(const Eigen::VectorXd& z) const;
  Eigen::VectorXd z_lo() const;
  Eigen::VectorXd z_hi() const;
  bool inside(const Eigen::VectorXd& z) const;
};

// "k0,beta_k,gamma_k,tau,mu" → the names, each checked against inferable_names() (InputError naming
// `option` and the accepted names for an unknown or repeated one).
std::vector<std::string> parse_parameter_list(const std::string& list, const std::string& option);

}  // namespace swelldem::infer
