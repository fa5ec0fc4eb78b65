// Priors and the sampled coordinates (infer/prior.hpp).
#include "swelldem/infer/prior.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem::infer {

double Prior::to_z(double v) const { return scale == Scale::log_uniform ? std::log(v) : v; }
double Prior::from_z(double z) const { return scale == Scale::log_uniform ? std::exp(z) : z; }

std::string Prior::describe() const {
  return fmt::format("{} on [{:.4g}, {:.4g}]", scale == Scale::log_uniform ? "log-uniform" : "uniform", lo, hi);
}

Prior make_prior(std::string name, Scale scale, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    throw InputError(fmt::format("prior of {}: bounds [{}, {}] must be finite with lo < hi", name, lo, hi));
  if (scale == Scale::log_uniform && !(lo > 0))
    throw InputError(fmt::format("prior of {}: a log-uniform prior needs lo > 0, got {}", name, lo));
  return Prior{std::move(name), scale, lo, hi};
}

const std::vector<std::string>& inferable_names() {
  static const std::vector<std::string> names = {"k0", "beta_k", "gamma_k", "tau", "mu"};
  return names;
}

int ParameterSet::index(const std::string& name) const {
  for (std::size_t i = 0; i < free.size(); ++i)
    if (free[i].name == name) return static_cast<int>(i);
  return -1;
}

ParameterValues ParameterSet::values(const Eigen::VectorXd& z) const {
  ParameterValues v;
  v << k0, beta_k, gamma_k, tau, mu;
  const auto& names = inferable_names();
  for (std::size_t i = 0; i < free.size(); ++i) {
    const auto at = std::find(names.begin(), names.end(), free[i].name) - names.begin();
    v[at] = free[i].from_z(z[static_cast<Eigen::Index>(i)]);
  }
  return v;
}

Eigen::VectorXd ParameterSet::z_lo() const {
  Eigen::VectorXd z(dimension());
  for (int i = 0; i < dimension(); ++i) z[i] = free[static_cast<std::size_t>(i)].z_lo();
  return z;
}

Eigen::VectorXd ParameterSet::z_hi() const {
  Eigen::VectorXd z(dimension());
  for (int i = 0; i < dimension(); ++i) z[i] = free[static_cast<std::size_t>(i)].z_hi();
  return z;
}

bool ParameterSet::inside(const Eigen::VectorXd& z) const {
  for (int i = 0; i < dimension(); ++i)
    if (!free[static_cast<std::size_t>(i)].inside_z(z[i])) return false;
  return true;
}

std::vector<std::string> parse_parameter_list(const std::string& list, const std::string& option) {
  const auto& names = inferable_names();
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw InputError(Location{option, 0, 0, ""},
                       fmt::format("unknown parameter '{}'; the parameters are {}", name, fmt::join(names, ", ")));
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw InputError(Location{option, 0, 0, ""}, fmt::format("parameter '{}' given twice", name));
    out.push_back(name);
  }
  if (out.empty()) throw InputError(Location{option, 0, 0, ""}, "no parameter given");
  std::vector<std::string> ordered;  // in the canonical order
  for (const auto& n : names)
    if (std::find(out.begin(), out.end(), n) != out.end()) ordered.push_back(n);
  return ordered;
}

}  // namespace swelldem::infer
