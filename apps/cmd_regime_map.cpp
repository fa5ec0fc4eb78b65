// swelldem regime-map — the 1D model's regime over a (p/K0, gamma_K) grid.
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/model1d.hpp"
#include "swelldem/report/model1d_report.hpp"
#include "options.hpp"

namespace swelldem::cli {
namespace {
constexpr double kMaxCells = 1e6;  // each cell is one analysis of the 1D model
}  // namespace

void add_regime_map(CLI::App& root) {
  struct Options {
    RegimeMapSpec spec;
    std::string out = "regime_map.csv", plot = "regime_map.png";
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand("regime-map",
                                "Regime of the 1D model (dilation, dilation-compaction, compaction) over a log grid "
                                "of p/K0 and gamma_K, as CSV and a PNG map with p_hat(gamma_K) (eq. 9) drawn over it.");
  auto& s = o->spec;
  c->add_option("--beta", s.beta_K, "beta_K, in (0, 1]")->capture_default_str()->check(unit_interval());
  c->add_option("--alpha-r", s.alpha_r, "alpha_r of eq. 1")->capture_default_str()->check(non_negative());
  c->add_option("--x-max", s.x_max, "largest x (fraction)")->capture_default_str()->check(positive());
  c->add_option("--p-min", s.p_over_K0_min, "smallest p/K0 (dimensionless)")->capture_default_str()->check(positive());
  c->add_option("--p-max", s.p_over_K0_max, "largest p/K0 (< 0.5)")->capture_default_str()->check(positive());
  c->add_option("--gamma-min", s.gamma_min, "smallest gamma_K (> 0)")->capture_default_str()->check(positive());
  c->add_option("--gamma-max", s.gamma_max, "largest gamma_K")->capture_default_str()->check(positive());
  c->add_option("--np", s.n_p, "cells along p/K0")->capture_default_str()->check(CLI::Range(1, 100000));
  c->add_option("--ngamma", s.n_gamma, "cells along gamma_K")->capture_default_str()->check(CLI::Range(1, 100000));
  c->add_option("--out", o->out, "CSV of the grid (empty: none)")->capture_default_str();
  c->add_option("--plot", o->plot, "map image, .png or .svg (empty: none)")->capture_default_str();
  c->add_flag("--json", o->json, "print a JSON summary (cell counts per regime) on stdout");
  c->callback([o] {
    if (static_cast<double>(o->spec.n_p) * o->spec.n_gamma > kMaxCells)
      refuse_option("--np", fmt::format("--np {} x --ngamma {} = {:.3g} cells, more than {:.0e}", o->spec.n_p,
                                        o->spec.n_gamma, static_cast<double>(o->spec.n_p) * o->spec.n_gamma, kMaxCells));
    std::optional<io::OutputFile> csv, plot;
    if (!o->out.empty()) csv.emplace(o->out);
    if (!o->plot.empty()) plot.emplace(o->plot);
    const auto cells = regime_map(o->spec);
    if (csv) csv->write(report::regime_map_csv(cells));
    if (plot) report::plot_regime_map(plot->path(), o->spec, cells);
    if (csv) csv->commit();
    if (plot) plot->commit();
    std::map<std::string, int> counts;
    for (const auto& cell : cells) ++counts[to_string(cell.summary.regime)];
    if (o->json) {
      nlohmann::json j;
      j["cells"] = cells.size();
      j["counts"] = counts;
      j["csv"] = o->out;
      j["plot"] = o->plot;
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("regime map: %zu cells (%d p/K0 x %d gamma_K)\n", cells.size(), o->spec.n_p, o->spec.n_gamma);
      for (const auto& [name, n] : counts) std::printf("  %-20s %d\n", name.c_str(), n);
      if (!o->out.empty()) std::printf("  csv:  %s\n", o->out.c_str());
      if (!o->plot.empty()) std::printf("  plot: %s\n", o->plot.c_str());
    }
  });
}

}  // namespace swelldem::cli
