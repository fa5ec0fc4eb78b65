#include "swelldem/fit/lack_of_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace swelldem::fit::detail {
namespace {

// Lack of fit: each group's t = (mean − k(x_g)) / SE with n_g − 1 degrees of
// freedom becomes the normal score u with the same tail probability, and
// Σ u² is compared with χ²(groups − free parameters). Mapping t to u first
// keeps the level: Σ t² against χ² rejects correct data at about twice the
// level with ~10 tests per group (their SEs are estimates). The SE is floored
// as the weights are, so exact synthetic data do not divide by zero.
// Uniform weights assume one variance for every test: there the test is the
// classical one, F = [Σ n_g r_g² / (G − p)] / [Σ (n_g − 1) sd_g² / (N − G)]
// against F(G − p, N − G) (lack of fit against pure error).
void lack_of_fit_uniform(const FitState& f, FitResult& res) {
  LackOfFit& l = res.lack_of_fit;
  double ss_lof = 0, ss_pe = 0, n = 0;
  std::vector<std::pair<double, std::size_t>> by_z;
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    const double r = res.groups[f.data_group[g]].residual, count = static_cast<double>(G.count);
    ss_lof += count * r * r;
    ss_pe += (count - 1.0) * G.sd * G.sd;
    n += count;
    by_z.emplace_back(std::abs(res.groups[f.data_group[g]].z), f.data_group[g]);
  }
  const double groups = static_cast<double>(f.groups.size());
  l.dof = groups - static_cast<double>(res.n_free);
  const double pe_dof = n - groups;
  l.tested = l.dof >= 1 && pe_dof >= 1 && ss_pe > 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  l.statistic = l.tested ? (ss_lof / l.dof) / (ss_pe / pe_dof) : nan;
  l.p_value =
      l.tested ? boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(l.dof, pe_dof),
                                                          l.statistic))
               : nan;
  l.rejected = l.tested && l.p_value < l.level;
  std::sort(by_z.begin(), by_z.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < by_z.size() && i < 3; ++i) l.worst_groups.push_back(by_z[i].second);
}

}  // namespace

// Each group's mean (of the tests the fit used) against the curve; RMSE and
// R² of the group means. A group the fit left without tests has count 0.
void group_results(const FitState& f, FitResult& res) {
  const auto& data = f.data;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  res.groups.assign(data.groups.size(), GroupFit{});
  for (std::size_t g = 0; g < data.groups.size(); ++g) {
    auto& o = res.groups[g];
    o.x = data.groups[g].x;
    o.fitted = res.stiffness(data.groups[g].x);
    o.band_se = res.stiffness_se(data.groups[g].x);
    o.mean = o.sd = o.se = o.residual = nan;
  }
  double ss = 0, mean_of_means = 0;
  for (const auto& g : f.groups) mean_of_means += g.mean;
  mean_of_means /= static_cast<double>(f.groups.size());
  double ss_tot = 0;
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    auto& o = res.groups[f.data_group[g]];
    o.count = G.count;
    o.mean = G.mean;
    o.sd = G.sd;
    o.se = G.se;
    o.residual = G.mean - o.fitted;
    o.z = G.se > 0 ? o.residual / G.se : 0.0;
    o.tau = f.tau[g];
    ss += o.residual * o.residual;
    ss_tot += (G.mean - mean_of_means) * (G.mean - mean_of_means);
  }
  res.rmse = std::sqrt(ss / static_cast<double>(f.groups.size()));
  res.r2 = ss_tot > 0 ? 1.0 - ss / ss_tot : 1.0;
}

void lack_of_fit(const FitState& f, FitResult& res) {
  LackOfFit& l = res.lack_of_fit;
  l.level = f.options.lack_of_fit_level;
  if (f.uniform) return lack_of_fit_uniform(f, res);
  std::vector<std::pair<double, std::size_t>> by_z;
  double sum = 0, n = 0;
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    if (G.count < 2) continue;
    const double se = std::max(G.se, kRelFloor * std::max(std::abs(G.mean), 1e-3 * f.k_scale()));
    const double t = res.groups[f.data_group[g]].residual / se;
    const boost::math::students_t_distribution<double> student(static_cast<double>(G.count) - 1.0);
    // the tail the t lies in, so that |u| is exact far out in either tail
    const double tail = boost::math::cdf(boost::math::complement(student, std::abs(t)));
    const double u = tail > 0 ? -boost::math::quantile(boost::math::normal_distribution<double>(), tail) : 40.0;
    sum += u * u;
    n += 1;
    by_z.emplace_back(std::abs(t), f.data_group[g]);
  }
  l.dof = n - static_cast<double>(res.n_free);
  l.tested = l.dof >= 1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  l.statistic = l.tested ? sum : nan;
  l.p_value = l.tested ? boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(l.dof),
                                                                  sum))
                       : nan;
  l.rejected = l.tested && l.p_value < l.level;
  std::sort(by_z.begin(), by_z.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; i < by_z.size() && i < 3; ++i) l.worst_groups.push_back(by_z[i].second);
}

}  // namespace swelldem::fit::detail

namespace swelldem::fit {

bool lack_of_fit_refused(const FitResult& r) { return r.lack_of_fit.rejected && !r.options.accept_lack_of_fit; }

}  // namespace swelldem::fit
