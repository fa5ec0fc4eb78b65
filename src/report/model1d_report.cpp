#include "swelldem/report/model1d_report.hpp"

#include <cmath>

#include <fmt/format.h>

#include "swelldem/report/plot.hpp"

namespace swelldem::report {

nlohmann::json to_json(const Model1dParams& q, const Model1dSummary& s, double x_max) {
  nlohmann::json j;
  j["inputs"] = {{"K0", q.K0}, {"beta_K", q.beta_K}, {"gamma_K", q.gamma_K},
                 {"alpha_r", q.alpha_r}, {"p", q.p}, {"x_max", x_max}};
  j["p_hat"] = s.p_hat;
  j["p_over_p_hat"] = s.p_hat > 0 ? nlohmann::json(q.p / s.p_hat) : nlohmann::json(nullptr);
  j["deps_dx0"] = s.deps_dx0;
  j["regime"] = to_string(s.regime);
  j["peak_x"] = s.peak_x;
  j["peak_eps"] = s.peak_eps;
  j["final_eps"] = s.final_eps;
  j["redilation_x"] = s.redilation_x >= 0.0 ? nlohmann::json(s.redilation_x) : nlohmann::json(nullptr);
  return j;
}

std::string model1d_text(const Model1dParams& q, const Model1dSummary& s, double x_max) {
  std::string t;
  t += fmt::format("1D two-particle model (paper eqs. 4-9)\n");
  t += fmt::format("  K0 = {:.6g}  beta_K = {:.6g}  gamma_K = {:.6g}  alpha_r = {:.6g}  x_max = {:.6g}\n", q.K0,
                   q.beta_K, q.gamma_K, q.alpha_r, x_max);
  t += s.p_hat > 0 ? fmt::format("  p            = {:.6g}  (p/p_hat = {:.4g})\n", q.p, q.p / s.p_hat)
                   : fmt::format("  p            = {:.6g}  (p_hat = 0: no load lets these particles dilate)\n", q.p);
  t += fmt::format("  p_hat (eq.9) = {:.6g}\n", s.p_hat);
  t += fmt::format("  deps/dx(0)   = {:.6g}  (eq. 8)\n", s.deps_dx0);
  t += fmt::format("  regime       = {}\n", to_string(s.regime));
  t += fmt::format("  peak         = {:.6g} at x = {:.6g}\n", s.peak_eps, s.peak_x);
  t += fmt::format("  eps_n(x_max) = {:.6g}\n", s.final_eps);
  if (s.redilation_x >= 0.0) t += fmt::format("  re-dilation after the minimum at x = {:.6g}\n", s.redilation_x);
  return t;
}

std::string model1d_curve_csv(const std::vector<Model1dPoint>& curve) {
  std::string s = "x,eps_n,eps_swelling,eps_softening,deps_dx\n";
  for (const auto& p : curve)
    s += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", p.x, p.eps_n, p.eps_swelling, p.eps_softening,
                     p.deps_dx);
  return s;
}

void plot_model1d(const std::filesystem::path& out, const Model1dParams& q, const Model1dSummary& s,
                  const std::vector<Model1dPoint>& curve) {
  std::vector<std::vector<double>> rows;
  for (const auto& p : curve) rows.push_back({p.x, p.eps_n, p.eps_swelling, -p.eps_softening});
  std::string body = datablock("curve", rows);
  body += fmt::format(
      "set title {}\nset xlabel 'x'\nset ylabel '{{/Symbol e}}_n'\nset grid\nset key top left\n"
      "set arrow from {:.10g}, graph 0 to {:.10g}, graph 1 nohead dt 3 lc rgb '#888888'\n"
      "plot $curve u 1:2 w l lw 2.5 lc rgb '#1f4e9c' t '{{/Symbol e}}_n (eq. 6)', "
      "$curve u 1:3 w l dt 2 lc rgb '#2a9d3f' t 'swelling part', "
      "$curve u 1:4 w l dt 2 lc rgb '#c0392b' t '- softening part'\n",
      quote(fmt::format("p/p̂ = {:.3g}, {{/Symbol g}}_K = {:.3g}, {{/Symbol b}}_K = {:.3g}: {}", q.p / s.p_hat,
                        q.gamma_K, q.beta_K, to_string(s.regime))),
      s.peak_x, s.peak_x);
  render(out, body);
}

std::string regime_map_csv(const std::vector<RegimeMapCell>& cells) {
  std::string s = "p_over_K0,gamma_K,regime,regime_code,peak_x,peak_eps,final_eps,p_hat_over_K0\n";
  for (const auto& c : cells)
    s += fmt::format("{:.10g},{:.10g},{},{},{:.10g},{:.10g},{:.10g},{:.10g}\n", c.p_over_K0, c.gamma_K,
                     to_string(c.summary.regime), static_cast<int>(c.summary.regime), c.summary.peak_x,
                     c.summary.peak_eps, c.summary.final_eps, c.summary.p_hat);
  return s;
}

void plot_regime_map(const std::filesystem::path& out, const RegimeMapSpec& spec,
                     const std::vector<RegimeMapCell>& cells) {
  // Draw each cell as a coloured box centred on its (log) grid point.
  std::vector<std::vector<double>> rows;
  for (const auto& c : cells) rows.push_back({std::log10(c.p_over_K0), std::log10(c.gamma_K),
                                             static_cast<double>(c.summary.regime)});
  std::vector<std::vector<double>> phat;
  for (int i = 0; i <= 200; ++i) {
    const double g = spec.gamma_min * std::pow(spec.gamma_max / spec.gamma_min, i / 200.0);
    const double p = Model1d::p_hat(1.0, spec.beta_K, g, spec.alpha_r);
    if (p >= spec.p_over_K0_min && p <= spec.p_over_K0_max) phat.push_back({std::log10(p), std::log10(g)});
  }
  const double dx = spec.n_p > 1 ? std::log10(spec.p_over_K0_max / spec.p_over_K0_min) / (spec.n_p - 1) : 0.1;
  const double dy = spec.n_gamma > 1 ? std::log10(spec.gamma_max / spec.gamma_min) / (spec.n_gamma - 1) : 0.1;
  std::string body = datablock("cells", rows) + datablock("phat", phat);
  body += fmt::format(
      "set title {}\n"
      "set xlabel 'log_{{10}}(p/K_0)'\nset ylabel 'log_{{10}}({{/Symbol g}}_K)'\n"
      "set xrange [{:.6g}:{:.6g}]\nset yrange [{:.6g}:{:.6g}]\n"
      "set key outside right top box opaque\nset style fill solid 1.0 noborder\n"
      "plot $cells u 1:($3==0 ? $2 : 1/0):({:.6g}):({:.6g}) w boxxy lc rgb '#9ecae1' t 'dilation', "
      "$cells u 1:($3==1 ? $2 : 1/0):({:.6g}):({:.6g}) w boxxy lc rgb '#fdae6b' t 'dilation-compaction', "
      "$cells u 1:($3==2 ? $2 : 1/0):({:.6g}):({:.6g}) w boxxy lc rgb '#e6550d' t 'compaction', "
      "$phat u 1:2 w l lw 2.5 lc rgb 'black' t 'p = p̂({{/Symbol g}}_K), eq. 9'\n",
      quote(fmt::format("1D model regimes: {{/Symbol b}}_K = {:.3g}, {{/Symbol a}}_r = {:.3g}, x_{{max}} = {:.3g}",
                        spec.beta_K, spec.alpha_r, spec.x_max)),
      std::log10(spec.p_over_K0_min) - dx / 2, std::log10(spec.p_over_K0_max) + dx / 2,
      std::log10(spec.gamma_min) - dy / 2, std::log10(spec.gamma_max) + dy / 2, dx / 2, dy / 2, dx / 2, dy / 2,
      dx / 2, dy / 2);
  render(out, body, 1000, 650);
}

}  // namespace swelldem::report
