#include "swelldem/fit/starts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/LU>

#include "swelldem/fit/residuals.hpp"

namespace swelldem::fit::detail {
namespace {

// Profile with both linear parameters free: y = a + b e^(−γ x) with a = p0 β,
// b = p0 (1 − β) from the 2×2 normal equations, clamped onto the bounds
// (a = 0: β → 0; b = 0: β = 1, no softening) when the solution leaves them.
bool profile_linear_pair(const Setup& s, double gamma, double& p0, double& beta) {
  const std::size_t n = s.gx.size();
  auto w = [&](std::size_t i) { return 1.0 / (s.gs[i] * s.gs[i]); };
  double s11 = 0, s12 = 0, s22 = 0, t1 = 0, t2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = std::exp(-gamma * s.gx[i]);
    s11 += w(i);
    s12 += w(i) * e;
    s22 += w(i) * e * e;
    t1 += w(i) * s.gy[i];
    t2 += w(i) * s.gy[i] * e;
  }
  const double det = s11 * s22 - s12 * s12;
  double a = 0, b = 0;
  if (std::abs(det) > 1e-14 * s11 * s22) {
    a = (s22 * t1 - s12 * t2) / det;
    b = (s11 * t2 - s12 * t1) / det;
  }
  if (!(std::abs(det) > 1e-14 * s11 * s22) || a < 0 || b < 0) {
    const double b0 = s22 > 0 ? t2 / s22 : 0.0;
    double c0 = 0, c1 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = std::exp(-gamma * s.gx[i]);
      c0 += w(i) * (s.gy[i] - b0 * e) * (s.gy[i] - b0 * e);
      c1 += w(i) * (s.gy[i] - t1 / s11) * (s.gy[i] - t1 / s11);
    }
    if (c0 <= c1) {
      a = 0;
      b = b0;
    } else {
      a = t1 / s11;
      b = 0;
    }
  }
  p0 = a + b;
  if (!(p0 > 0)) return false;
  beta = a / p0;
  return true;
}

// Weighted least squares of y = a + b e^(−γ x) for given γ with the fixed
// parameters imposed; returns the start and its cost. Used for the profile scan.
bool profile_point(const Setup& s, double gamma, Start& out, double& cost) {
  const bool fk = !s.free[0], fb = !s.free[1];
  double p0 = 0, beta = 0;
  const std::size_t n = s.gx.size();
  auto w = [&](std::size_t i) { return 1.0 / (s.gs[i] * s.gs[i]); };
  if (fk && fb) {
    p0 = s.fixed_value[0];
    beta = s.fixed_value[1];
  } else if (fb) {
    beta = s.fixed_value[1];
    double num = 0, den = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double h = beta + (1 - beta) * std::exp(-gamma * s.gx[i]);
      num += w(i) * s.gy[i] * h;
      den += w(i) * h * h;
    }
    if (!(den > 0)) return false;
    p0 = num / den;
  } else if (fk) {
    p0 = s.fixed_value[0];
    double num = 0, den = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = std::exp(-gamma * s.gx[i]);
      num += w(i) * (s.gy[i] - p0 * e) * (1 - e);
      den += w(i) * p0 * (1 - e) * (1 - e);
    }
    beta = den > 0 ? num / den : 0.01;
  } else if (!profile_linear_pair(s, gamma, p0, beta)) {
    return false;
  }
  if (!(p0 > 0) || !std::isfinite(p0)) return false;
  beta = std::clamp(beta, 1e-4, 1.0);
  out.p = {p0, beta, gamma};
  cost = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (s.gy[i] - eq2(p0, beta, gamma, s.gx[i])) / s.gs[i];
    cost += r * r;
  }
  return std::isfinite(cost);
}

// The log-linear start: ln k ≈ ln k0 − γ x for small β, weighted by
// var(ln y) ≈ (s/y)², with the fixed parameters imposed.
Start log_linear_start(const Setup& s) {
  const std::size_t n = s.gx.size();
  const double x_max = *std::max_element(s.gx.begin(), s.gx.end());
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ly = std::log(std::max(s.gy[i], 1e-300));
    const double w = (s.gy[i] / s.gs[i]) * (s.gy[i] / s.gs[i]);  // var(ln y) ≈ (s/y)²
    sw += w;
    sx += w * s.gx[i];
    sy += w * ly;
    sxx += w * s.gx[i] * s.gx[i];
    sxy += w * s.gx[i] * ly;
  }
  Start st;
  const double beta = s.free[1] ? 0.01 : s.fixed_value[1];
  double slope = 0, icpt = sy / sw;
  if (!s.free[0]) {
    icpt = std::log(s.fixed_value[0]);
    slope = sxx > 0 ? (sxy - icpt * sx) / sxx : 0.0;
  } else if (!s.free[2]) {
    slope = -s.fixed_value[2];
    icpt = (sy - slope * sx) / sw;
  } else {
    const double det = sw * sxx - sx * sx;
    slope = det > 0 ? (sw * sxy - sx * sy) / det : 0.0;
    icpt = (sy - slope * sx) / sw;
  }
  st.p = {s.free[0] ? std::exp(icpt) : s.fixed_value[0], beta,
          s.free[2] ? std::max(-slope, 0.1 / std::max(x_max, 1e-12)) : s.fixed_value[2]};
  return st;
}

// Adds to `starts` the local minima of a profile scan over γ, best first, one
// per basin (the grid span between the neighbouring local maxima), none in a
// basin a start already lies in and none whose profile cost is over 1.5 × the
// best: Ceres only descends within a basin and the profile is exact in the
// linear parameters, so such a start cannot win (on the shipped data: a
// spurious basin near γ = 60 at 40 × the cost).
void add_profile_starts(const Setup& s, int max_starts, std::vector<Start>& starts) {
  const double x_max = *std::max_element(s.gx.begin(), s.gx.end());
  std::vector<double> grid;
  if (s.free[2]) {
    grid.push_back(0.0);
    const double lo = 0.1 / std::max(x_max, 1e-12), hi = 30.0 / std::max(x_max, 1e-12);
    const int m = 40;
    for (int i = 0; i < m; ++i) grid.push_back(lo * std::pow(hi / lo, i / double(m - 1)));
  } else {
    grid.push_back(s.fixed_value[2]);
  }
  std::vector<Start> pts(grid.size());
  std::vector<double> cost(grid.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> ok(grid.size(), false);
  for (std::size_t i = 0; i < grid.size(); ++i) ok[i] = profile_point(s, grid[i], pts[i], cost[i]);
  std::vector<std::size_t> minima;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!ok[i]) continue;
    const bool left = i == 0 || !ok[i - 1] || cost[i] <= cost[i - 1];
    const bool right = i + 1 == grid.size() || !ok[i + 1] || cost[i] <= cost[i + 1];
    if (left && right) minima.push_back(i);
  }
  std::sort(minima.begin(), minima.end(), [&](std::size_t a, std::size_t b) { return cost[a] < cost[b]; });
  auto basin = [&](std::size_t m) {
    std::size_t lo = m, hi = m;
    while (lo > 0 && ok[lo - 1] && cost[lo - 1] >= cost[lo]) --lo;
    while (hi + 1 < grid.size() && ok[hi + 1] && cost[hi + 1] >= cost[hi]) ++hi;
    return std::pair<double, double>(lo == 0 ? -1.0 : grid[lo], hi + 1 == grid.size() ? 1e300 : grid[hi]);
  };
  const double best_cost = minima.empty() ? 0.0 : cost[minima.front()];
  for (std::size_t i : minima) {
    if (static_cast<int>(starts.size()) >= max_starts) break;
    if (cost[i] > 1.5 * best_cost) break;
    const auto [g_lo, g_hi] = basin(i);
    bool covered = false;
    for (const auto& o : starts) covered = covered || (o.p[2] >= g_lo && o.p[2] <= g_hi);
    if (covered) continue;
    Start st = pts[i];
    if (s.free[2] && st.p[2] <= 0.0) st.p[2] = 0.1 / std::max(x_max, 1e-12);  // off the bound
    starts.push_back(st);
  }
}

}  // namespace

// Starting points: the log-linear fit, then the profile scan's minima.
std::vector<Start> starting_points(const Setup& s, int max_starts) {
  std::vector<Start> starts{log_linear_start(s)};
  if (max_starts > 1) add_profile_starts(s, max_starts, starts);
  return starts;
}

}  // namespace swelldem::fit::detail
