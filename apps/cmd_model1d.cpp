// swelldem model1d — the analytical two-particle model (eqs. 4–9).
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "commands.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/model1d.hpp"
#include "swelldem/report/model1d_report.hpp"
#include "options.hpp"

namespace swelldem::cli {

void add_model1d(CLI::App& root) {
  struct Options {
    Model1dParams q;
    double p = -1.0;
    double x_max = 0.5;
    int points = 201;
    std::string out, plot;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand("model1d",
                                "Closed-form two-particle model: eps_n(x) (eq. 6), slope (eqs. 7-8), p_hat (eq. 9), "
                                "peak and regime. Units: K0 and p in any consistent unit of force per length.");
  c->add_option("--K0", o->q.K0, "stiffness of the 1D system at x = 0")->capture_default_str()->check(positive());
  c->add_option("--beta", o->q.beta_K, "beta_K = K(inf)/K0, in (0, 1]")->capture_default_str()->check(unit_interval());
  c->add_option("--gamma", o->q.gamma_K, "gamma_K, softening rate (1 per unit of x), >= 0")
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--alpha-r", o->q.alpha_r, "alpha_r of eq. 1 (1 per unit of x)")
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--p", o->p, "vertical stress, same unit as K0 [default: p_hat/10]")->check(non_negative());
  c->add_option("--x-max", o->x_max, "largest x (fraction)")->capture_default_str()->check(positive());
  c->add_option("--points", o->points, "number of curve points for --out/--plot")->capture_default_str()
      ->check(CLI::Range(2, 10000000));
  c->add_option("--out", o->out, "write the curve as CSV (x, eps_n, eps_swelling, eps_softening, deps_dx)");
  c->add_option("--plot", o->plot, "draw the curve (.png or .svg)");
  c->add_flag("--json", o->json, "print one JSON object on stdout instead of a table");
  c->callback([o] {
    std::optional<io::OutputFile> csv, plot;
    if (!o->out.empty()) csv.emplace(o->out);
    if (!o->plot.empty()) plot.emplace(o->plot);
    Model1dParams q = o->q;
    const bool default_p = o->p < 0.0;
    q.p = default_p ? Model1d::p_hat(q.K0, q.beta_K, q.gamma_K, q.alpha_r) / 10.0 : o->p;
    if (default_p && !(std::isfinite(q.p) && q.p > 0.0))
      refuse_option("--p", fmt::format("the default p = p_hat/10 (eq. 9) is {} for gamma_K = {} and alpha_r = {}; "
                                       "give --p",
                                       q.p, q.gamma_K, q.alpha_r));
    const Model1d model = [&] {
      try {
        return Model1d(q);
      } catch (const InputError& e) {
        if (!default_p) throw;
        throw InputError(fmt::format("{} (p is by default p_hat/10 of eq. 9 with gamma_K = {:.6g} and alpha_r = {:.6g}; "
                                     "give --p)",
                                     e.what(), q.gamma_K, q.alpha_r));
      }
    }();
    const Model1dSummary s = model.analyse(o->x_max);
    if (!o->out.empty() || !o->plot.empty()) {
      const auto curve = model.curve(o->x_max, o->points);
      if (csv) csv->write(report::model1d_curve_csv(curve));
      if (plot) report::plot_model1d(plot->path(), q, s, curve);
      if (csv) csv->commit();
      if (plot) plot->commit();
    }
    if (o->json)
      std::printf("%s\n", report::to_json(q, s, o->x_max).dump(2).c_str());
    else
      std::printf("%s", report::model1d_text(q, s, o->x_max).c_str());
  });
}

}  // namespace swelldem::cli
