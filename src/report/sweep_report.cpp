// The files of a force sweep (see sweep_report.hpp).
#include "swelldem/report/sweep_report.hpp"

#include <fmt/format.h>

#include "swelldem/dem/scene.hpp"
#include "swelldem/report/plot.hpp"
#include "swelldem/report/run_report.hpp"

namespace swelldem::report {

std::string dem_regime_name(const SweepRun& run) { return run.dem_regime ? to_string(*run.dem_regime) : "none"; }

std::vector<std::string> sweep_curve_names(const std::vector<SweepRun>& runs) {
  auto name = [](double f, bool exact) { return exact ? fmt::format("curve_F{}N.csv", f) : fmt::format("curve_F{:.4g}N.csv", f); };
  std::vector<std::string> names;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    bool shared = false;
    for (std::size_t j = 0; j < runs.size(); ++j)
      shared = shared || (j != i && name(runs[j].force, false) == name(runs[i].force, false));
    names.push_back(name(runs[i].force, shared));
  }
  return names;
}

std::string stopped_runs(const std::vector<SweepRun>& runs) {
  std::string s;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!runs[i].result.complete)
      s += fmt::format("run {} (F = {} N) stopped: {}\n", i, runs[i].force, runs[i].result.stop_message);
  return s;
}

std::string sweep_csv(const std::vector<SweepRun>& runs) {
  std::string s = "force_N,peak_dh_h0,peak_x,final_dh_h0,regime,model1d_regime,p_over_K0,h0_m,complete\n";
  for (const auto& r : runs)
    s += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{},{},{:.6g},{:.10g},{}\n", r.force, r.result.peak_dh_h0,
                     r.result.peak_x, r.result.final_dh_h0, dem_regime_name(r), to_string(r.model1d_regime),
                     r.p_over_K0, r.result.h0, r.result.complete ? "true" : "false");
  return s;
}

nlohmann::json sweep_json(const std::vector<SweepRun>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : runs)
    list.push_back({{"force", r.force},
                    {"peak_dh_h0", r.result.peak_dh_h0},
                    {"peak_x", r.result.peak_x},
                    {"final_dh_h0", r.result.final_dh_h0},
                    {"regime", dem_regime_name(r)},
                    {"model1d_regime", to_string(r.model1d_regime)},
                    {"model1d_p_over_K0", r.p_over_K0},
                    {"h0", r.result.h0},
                    {"complete", r.result.complete},
                    {"stop_message", r.result.stop_message},
                    {"steps", r.result.steps},
                    {"wall_s", r.result.wall_s}});
  return {{"runs", list}, {"force_unit", "N"}};
}

void plot_sweep(const std::filesystem::path& out, const std::vector<SweepRun>& runs) {
  std::string body;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::vector<std::vector<double>> rows;
    const auto& c = runs[k].result.curve;
    const double last_step = c.empty() ? 1.0 : std::max(1.0, static_cast<double>(c.back().step - c.front().step));
    for (const auto& p : c) rows.push_back({static_cast<double>(p.step - c.front().step) / last_step, p.x, p.dh_h0});
    body += datablock(fmt::format("run{}", k), rows);
  }
  auto plots = [&](const char* using_cols) {
    std::string s = "plot ";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const double t = runs.size() > 1 ? static_cast<double>(k) / static_cast<double>(runs.size() - 1) : 0.0;
      s += fmt::format("{}$run{} u {} w l lw 2 lc palette frac {:.4f} t '{:.3g} N'", k ? ", " : "", k, using_cols, t,
                       runs[k].force);
    }
    return s + "\n";
  };
  body +=
      "set palette defined (0 '#2c7bb6', 0.5 '#fdae61', 1 '#d7191c')\nunset colorbox\n"
      "set multiplot layout 1,2 margins 0.07,0.86,0.12,0.9 spacing 0.08\n"
      "set grid\nset ylabel '{/Symbol D}h/h_0'\nset key off\n"
      "set title '(a) against normalised step'\nset xlabel 'normalised step'\n";
  body += plots("1:3");
  body += "set title '(b) against x'\nset xlabel 'x'\nset key outside right top title 'F'\nunset ylabel\n";
  body += plots("2:3");
  body += "unset multiplot\n";
  render(out, body, 1300, 550);
}

nlohmann::json write_sweep(const io::OutputDir& out, const dem::Scene& scene, const std::vector<SweepRun>& runs,
                           int ranks, int threads, bool plot) {
  const auto curve_names = sweep_curve_names(runs);
  for (std::size_t i = 0; i < runs.size(); ++i) out.write(curve_names[i], curve_csv(runs[i].result));
  if (const std::string stopped = stopped_runs(runs); !stopped.empty()) out.write(io::kIncompleteName, stopped);
  out.write("sweep.csv", sweep_csv(runs));
  nlohmann::json j = sweep_json(runs);
  j["ranks"] = ranks;
  j["threads"] = threads;
  nlohmann::json file = j;
  file["scene"] = dem::to_json(scene);
  out.write("sweep.json", file.dump(2) + "\n");
  if (plot) plot_sweep(out.path("sweep.png"), runs);
  return j;
}

}  // namespace swelldem::report
