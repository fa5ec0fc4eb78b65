#include "swelldem/fit/cycles.hpp"

#include <algorithm>
#include <cmath>

namespace swelldem::fit {
namespace {

constexpr double kHoldTolerance = 1e-4;  // of the travel: a step this small is a hold

BranchKind kind_of(double step, double tol) {
  return step > tol ? BranchKind::loading : step < -tol ? BranchKind::unloading : BranchKind::hold;
}

// Least-squares slope of f on d over the readings of [b, e] in contact (after
// the contact, d > 0, and f > level); NaN with fewer than 2.
double slope_in_contact(const std::vector<double>& d, const std::vector<double>& f, std::size_t b, std::size_t e,
                        double level) {
  double n = 0, sd = 0, sf = 0, sdd = 0, sdf = 0;
  for (std::size_t j = b; j <= e; ++j) {
    if (!(d[j] > 0.0 && f[j] > level)) continue;
    n += 1, sd += d[j], sf += f[j], sdd += d[j] * d[j], sdf += d[j] * f[j];
  }
  const double sxx = sdd - sd * sd / n;
  if (n < 2 || !(sxx > 0)) return std::numeric_limits<double>::quiet_NaN();
  return (sdf - sd * sf / n) / sxx;
}

double mean_of(const std::vector<double>& v) {
  double s = 0, n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, n += 1;
  return n > 0 ? s / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::vector<Branch> split_branches(const std::vector<double>& d) {
  std::vector<Branch> out;
  if (d.size() < 2) return {Branch{BranchKind::loading, 0, d.empty() ? 0 : d.size() - 1}};
  const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
  const double tol = kHoldTolerance * (*hi - *lo);
  for (std::size_t j = 1; j < d.size(); ++j) {
    const BranchKind k = kind_of(d[j] - d[j - 1], tol);
    if (out.empty() || out.back().kind != k)
      out.push_back({k, j - 1, j});
    else
      out.back().end = j;
  }
  // a hold before any loading (readings at rest before the piston moves) is part of the first loading
  if (out.size() > 1 && out.front().kind == BranchKind::hold && out[1].kind == BranchKind::loading) {
    out[1].begin = out.front().begin;
    out.erase(out.begin());
  }
  return out;
}

std::vector<Cycle> cycles_of(const std::vector<Branch>& branches, const std::vector<double>& d,
                             const std::vector<double>& f, double diameter, double level) {
  std::vector<Cycle> cycles;
  for (const Branch& b : branches) {
    if (b.kind == BranchKind::loading) {
      Cycle c;
      c.loading = slope_in_contact(d, f, b.begin, b.end, level) / diameter;
      c.peak_displacement = d[b.end];
      c.peak_force = f[b.end];
      cycles.push_back(c);
      continue;
    }
    if (cycles.empty()) continue;  // unloading or a hold before the first loading: no cycle yet
    Cycle& c = cycles.back();
    if (b.kind == BranchKind::hold && std::isnan(c.relaxation)) {
      c.relaxation = f[b.begin] - f[b.end];
      c.relaxation_fraction = f[b.begin] > 0 ? c.relaxation / f[b.begin] : std::numeric_limits<double>::quiet_NaN();
    } else if (b.kind == BranchKind::unloading && std::isnan(c.unloading)) {
      c.unloading = slope_in_contact(d, f, b.begin, b.end, level) / diameter;
    }
  }
  return cycles;
}

CycleSummary summarise_cycles(const std::vector<std::vector<Cycle>>& per_test, double tolerance) {
  CycleSummary s;
  s.tolerance = tolerance;
  for (const auto& t : per_test)
    if (t.size() >= 2) ++s.tests, s.cycles = std::max(s.cycles, t.size());
  if (s.tests == 0) return s;
  std::vector<double> u_to_l;
  for (std::size_t n = 0; n < s.cycles; ++n) {
    std::vector<double> rl, ru;
    for (const auto& t : per_test) {
      if (t.size() < 2 || n >= t.size()) continue;
      rl.push_back(t[n].loading / t[0].loading);
      ru.push_back(t[n].unloading / t[0].unloading);
      u_to_l.push_back(t[n].unloading / t[n].loading);
    }
    s.loading_ratio.push_back(mean_of(rl));
    s.unloading_ratio.push_back(mean_of(ru));
    if (std::abs(s.loading_ratio.back() - 1.0) > tolerance) s.loading_constant = false;
    if (std::abs(s.unloading_ratio.back() - 1.0) > tolerance) s.unloading_constant = false;
  }
  s.unloading_to_loading = mean_of(u_to_l);
  s.unloading_differs = std::isfinite(s.unloading_to_loading) && std::abs(s.unloading_to_loading - 1.0) > tolerance;
  return s;
}

}  // namespace swelldem::fit
