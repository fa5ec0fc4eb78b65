#include "swelldem/fit/fit_state.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem::fit::detail {

FitState::FitState(const CompressionData& d, const FitOptions& o)
    : data(d), options(o), robust(o.loss != Loss::none), uniform(o.weights == Weights::uniform) {}

FitState::~FitState() = default;

// The tests the fit uses. Brittle::include: all of them, in the groups as
// read. Brittle::exclude: a test whose window R² is below min_r2 is left out
// and its group's statistics are those of the others (a group left without
// tests drops out of the fit).
void select_tests(FitState& f, FitResult& res) {
  const auto& data = f.data;
  f.group_of.assign(data.tests.size(), kLeftOut);
  for (const auto& t : data.tests) res.n_brittle += brittle(t, f.options.min_r2) ? 1 : 0;
  const bool exclude = f.options.brittle == Brittle::exclude && res.n_brittle > 0;
  for (std::size_t g = 0; g < data.groups.size(); ++g) {
    const auto& G = data.groups[g];
    std::vector<std::size_t> kept;
    for (std::size_t i : G.tests)
      if (!exclude || !brittle(data.tests[i], f.options.min_r2)) kept.push_back(i);
    res.n_excluded += G.tests.size() - kept.size();
    if (kept.empty()) continue;
    for (std::size_t i : kept) f.group_of[i] = f.groups.size();
    f.data_group.push_back(g);
    f.groups.push_back(kept.size() == G.tests.size() ? G : summarise_group(data.tests, G.x, kept));
  }
  if (f.groups.empty()) throw InputError(fmt::format("every test has a window R2 below --min-r2 {:g}: nothing left "
                                                     "to fit with --brittle exclude", f.options.min_r2));
  for (std::size_t i = 0; i < data.tests.size(); ++i)
    if (f.used(i)) res.n_points += data.tests[i].n_window;
}

// The stiffness scale (largest group mean, or a fixed k0) and the fixed values
// in scaled units (check_options() has checked them against the bounds of eq. 2).
Setup make_setup(const std::vector<CompressionGroup>& groups, const FitOptions& options) {
  Setup s;
  double k_scale = 0;
  for (const auto& g : groups) k_scale = std::max(k_scale, g.mean);
  if (options.fixed.k0) k_scale = *options.fixed.k0;
  if (!(k_scale > 0)) throw InputError("all apparent stiffnesses are zero: nothing to fit");
  s.k_scale = k_scale;
  for (Parameter p : kParameters) {
    const auto i = static_cast<std::size_t>(index(p));
    s.free[i] = !options.fixed[p].has_value();
    if (!s.free[i]) s.fixed_value[i] = p == Parameter::k0 ? *options.fixed[p] / k_scale : *options.fixed[p];
  }
  return s;
}

void check_determined(const FitState& f, std::size_t n_free) {
  if (n_free == 0) throw InputError("every parameter is fixed: nothing to fit");
  if (f.groups.size() < n_free)
    throw InputError(f.data.water_column,
                     fmt::format("{} distinct water content{} but {} free parameters: eq. 2 is under-determined; "
                                 "fix parameters with --fix (e.g. --fix beta_k=0.01) or add water contents",
                                 f.groups.size(), f.groups.size() == 1 ? "" : "s", n_free));
}

// Weights 1/SE² need a scatter per group: at least 2 tests (3 with a robust loss).
void check_group_sizes(const FitState& f) {
  for (const auto& g : f.groups) {
    const std::size_t need = f.robust ? 3 : 2;
    if (!f.uniform && g.count < need) {
      const auto& t = f.data.tests[g.tests.front()];
      Location where = f.data.water_column;
      where.line = t.line.empty() ? 0 : t.line.front();
      throw InputError(where, fmt::format("water content {:g} has {} test{}: {} need at least {} tests per water "
                                          "content to estimate the scatter; use --weights uniform or add tests",
                                          g.x, g.count, g.count == 1 ? "" : "s",
                                          f.robust ? "a robust loss and weights 1/SE²" : "weights 1/SE²", need));
    }
  }
}

// The group scatter used for weights and for flagging, the scaled group data,
// and the per-residual scale of each group (N/m²): the SE of the mean
// (two-stage), the robust scatter of one test (robust two-stage), or uniform.
void group_scales(FitState& f) {
  const auto& data = f.data;
  const double k_scale = f.k_scale();
  f.robust_sd.resize(f.groups.size());
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    f.robust_sd[g] = std::max(G.mad_sd, kRelFloor * std::max(std::abs(G.median), 1e-3 * k_scale));
    f.s.gx.push_back(G.x);
    f.s.gy.push_back(G.mean / k_scale);
    const double se =
        f.uniform ? 1.0 : std::max(G.se, kRelFloor * std::max(std::abs(G.mean), 1e-3 * k_scale)) / k_scale;
    f.s.gs.push_back(se);
  }
  // pooled robust scatter for uniform robust fits
  double pooled_robust = 0;
  {
    std::vector<double> dev;
    for (std::size_t i = 0; i < data.tests.size(); ++i)
      if (f.used(i)) dev.push_back(std::abs(data.tests[i].stiffness - f.groups[f.group_of[i]].median));
    std::sort(dev.begin(), dev.end());
    pooled_robust = std::max(1.4826 * dev[dev.size() / 2], kRelFloor * k_scale);
  }
  f.scale_si.resize(f.groups.size());
  for (std::size_t g = 0; g < f.groups.size(); ++g) {
    const auto& G = f.groups[g];
    if (f.uniform)
      f.scale_si[g] = f.robust ? pooled_robust : 1.0;  // 1 N/m²: the reduced χ² is then the residual variance
    else
      f.scale_si[g] =
          f.robust ? f.robust_sd[g] : std::max(G.se, kRelFloor * std::max(std::abs(G.mean), 1e-3 * k_scale));
  }
}

}  // namespace swelldem::fit::detail
