#include "swelldem/fit/test_flags.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <fmt/format.h>

#include "swelldem/fit/solve.hpp"

namespace swelldem::fit {

std::string brittle_tests_text(const CompressionData& data, double min_r2) {
  std::string s;
  for (const auto& t : data.tests) {
    if (!detail::brittle(t, min_r2)) continue;
    s += s.empty() ? "" : ", ";
    s += t.id;
    if (t.brittle_break.found)
      s += fmt::format(" at {:.3g} um from contact (force drop below 90 % of its peak{})",
                       t.brittle_break.displacement * 1e6,
                       t.r2 < min_r2 ? fmt::format("; window R2 {:.3f} < {:g}", t.r2, min_r2) : "");
    else
      s += fmt::format(" (window R2 {:.3f} < {:g})", t.r2, min_r2);
  }
  return s;
}

}  // namespace swelldem::fit

namespace swelldem::fit::detail {
namespace {

// Global mode: a test's random effect, and the mean robust weight of its
// window points; adds the squared point residuals to `ssp`.
void point_results(const FitState& f, const FitResult& res, std::size_t i, TestFit& o, double& ssp) {
  const auto& t = f.data.tests[i];
  o.effect = f.tau[f.group_of[i]] * f.z[i];
  const double K = (o.fitted + o.effect) * t.diameter;
  double wsum = 0;
  for (std::size_t j = 0; j < t.force.size(); ++j) {
    const double d = t.displacement[j];
    if (!in_window(d, f.data.window)) continue;
    ssp += (t.force[j] - K * d) * (t.force[j] - K * d);
    wsum += robust_weight(f.loss.get(), (t.force[j] - K * d) / res.sigma_noise);
  }
  o.point_weight = wsum / static_cast<double>(t.n_window);
}

// A test is flagged for a low R² in the window (a brittle break) or for a
// robust z beyond flag_z against the other tests of its water content.
void flag_test(const FitOptions& options, const CompressionTest& t, TestFit& o) {
  if (t.brittle_break.found) {
    o.flagged = true;
    o.reason = fmt::format("broke at {:.3g} um from contact (force {:.4g} N dropped to {:.4g} N): {}{}",
                           t.brittle_break.displacement * 1e6, t.brittle_break.force, t.brittle_break.after,
                           t.brittle_break.ends_window ? "the window ends there"
                                                       : "the window runs on past it (--at-break end ends it)",
                           o.excluded ? "; left out of the fit" : "");
  }
  if (t.contact.toe_flag) {
    o.flagged = true;
    o.reason += fmt::format("{}toe: the initial loading branch extended to zero force meets it outside the "
                            "readings before the onset; contact taken at the last reading in the noise",
                            o.reason.empty() ? "" : "; ");
  }
  if (t.r2 < options.min_r2) {
    o.flagged = true;
    o.reason += fmt::format("{}R2 = {:.3f} < {:g}: brittle break or non-linear curve in the window{}",
                            o.reason.empty() ? "" : "; ", t.r2,
                           options.min_r2, o.excluded ? "; left out of the fit" : "");
  }
  if (std::abs(o.z) > options.flag_z) {
    o.flagged = true;
    o.reason += fmt::format("{}robust z = {:.1f} against the other tests at its water content: outlier",
                            o.reason.empty() ? "" : "; ", o.z);
  }
}

// Rousseeuw and Croux's Qn: d_n · 2.2219 · the k-th smallest of the n(n−1)/2
// distances |k_i − k_j|, k = h(h−1)/2 with h = ⌊n/2⌋ + 1; d_n their
// small-sample factor (n > 9: n/(n + 1.4) odd, n/(n + 3.8) even). A standard
// deviation for normal data like the MAD's, with 50 % breakdown too, but
// steadier on ~10 tests: the flag rule |z| > 3.5 marks 0.5 % of clean normal
// tests with Qn against 1.7 % with the MAD (n = 10, simulated).
double qn_scatter(const CompressionData& data, const CompressionGroup& g) {
  const std::size_t n = g.tests.size();
  if (n < 2) return 0.0;
  std::vector<double> dist;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      dist.push_back(std::abs(data.tests[g.tests[a]].stiffness - data.tests[g.tests[b]].stiffness));
  const std::size_t h = n / 2 + 1, k = h * (h - 1) / 2;
  std::nth_element(dist.begin(), dist.begin() + static_cast<std::ptrdiff_t>(k - 1), dist.end());
  constexpr double small[10] = {0, 0, 0.399, 0.994, 0.512, 0.844, 0.611, 0.857, 0.669, 0.872};
  const double nd = static_cast<double>(n);
  const double dn = n <= 9 ? small[n] : n % 2 == 1 ? nd / (nd + 1.4) : nd / (nd + 3.8);
  return dn * 2.2219 * dist[k - 1];
}

}  // namespace

// Each test against the curve, its robust weight and its flags. The z of a
// test is (k − median) / Qn scatter of its group as read (every test of the
// group, so a misfit of the curve flags nothing).
void test_results(const FitState& f, FitResult& res) {
  const auto& data = f.data;
  res.tests.resize(data.tests.size());
  for (std::size_t g = 0; g < data.groups.size(); ++g) {
    const auto& G = data.groups[g];
    res.groups[g].flag_scale =
        std::max(qn_scatter(data, G), kRelFloor * std::max(std::abs(G.median), 1e-3 * f.k_scale()));
  }
  double ssp = 0;
  for (std::size_t i = 0; i < data.tests.size(); ++i) {
    const auto& t = data.tests[i];
    auto& o = res.tests[i];
    o.fitted = res.stiffness(t.x);
    o.residual = t.stiffness - o.fitted;
    const auto& G = data.groups[t.group];
    o.z = G.count >= 3 ? (t.stiffness - G.median) / res.groups[t.group].flag_scale : 0.0;
    o.weight = f.test_weight[i];
    o.excluded = !f.used(i);
    if (f.gproblem && f.used(i)) point_results(f, res, i, o, ssp);
    flag_test(f.options, t, o);
    if (o.flagged) res.flagged_tests.push_back(t.id);
  }
  if (f.gproblem) res.rmse_points = std::sqrt(ssp / static_cast<double>(std::max<std::size_t>(res.n_points, 1)));
}

}  // namespace swelldem::fit::detail
