#include "swelldem/report/record_figures.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "swelldem/report/plot.hpp"

namespace swelldem::report {

using fit::CompressionData;
using fit::CompressionTest;

namespace {

bool percent(const CompressionData& d) { return d.units.water == "w_percent"; }
double water_out(const CompressionData& d, double x) { return percent(d) ? x * 100.0 : x; }
// "force_mN" → "mN"
std::string unit_of(const std::string& column) {
  const auto u = column.rfind('_');
  return u == std::string::npos ? column : column.substr(u + 1);
}

// Panels in a grid of at most `max_columns` columns: {rows, columns}.
std::pair<std::size_t, std::size_t> grid(std::size_t panels, std::size_t max_columns) {
  const std::size_t columns = std::max<std::size_t>(1, std::min(panels, max_columns));
  return {(panels + columns - 1) / columns, columns};
}

// Where the stiffness window of a test ends, in m from contact: at the break
// that ended it, else at the window's edge.
double window_end(const CompressionTest& t, double window) {
  return t.brittle_break.ends_window ? t.brittle_break.displacement : window;
}

std::string flag_words(const CompressionTest& t) {
  std::string s;
  if (t.brittle_break.found) s += fmt::format(", break at {:.3g} um", t.brittle_break.displacement * 1e6);
  if (t.contact.toe_flag) s += ", toe";
  return s;
}

// One panel: test i of the data (its datablocks are named after i).
std::string curve_panel(const CompressionData& d, std::size_t i) {
  const CompressionTest& t = d.tests[i];
  const double du = d.units.displacement_to_si, fu = d.units.force_to_si;
  const double c = t.contact.displacement, tare = t.contact.tare, end = window_end(t, d.window);
  std::vector<std::vector<double>> raw, window, line;
  for (std::size_t j = 0; j < t.raw_displacement.size(); ++j)
    raw.push_back({t.raw_displacement[j] / du, t.raw_force[j] / fu});
  for (std::size_t j = 0; j < t.displacement.size(); ++j)
    if (fit::in_window(t.displacement[j], d.window))
      window.push_back({(t.displacement[j] + c) / du, (t.force[j] + tare) / fu});
  line.push_back({c / du, tare / fu});
  line.push_back({(c + end) / du, (tare + t.apparent_stiffness * end) / fu});
  const std::string n = std::to_string(i);
  std::string s = datablock("raw" + n, raw) + datablock("line" + n, line);
  if (!window.empty()) s += datablock("win" + n, window);
  const std::string title = fmt::format("{}: k = {:.3g} N/m²{}", t.id, t.stiffness, flag_words(t));
  s += fmt::format("set title {} font ',9' noenhanced\nunset arrow\n", quote(title));
  s += fmt::format("set arrow 1 from {:.10g}, graph 0 to {:.10g}, graph 1 nohead lw 1.5 lc rgb '#2e8b57'\n", c / du,
                   c / du);
  s += fmt::format("set arrow 2 from {:.10g}, graph 0 to {:.10g}, graph 1 nohead lw 1.5 dt 2 lc rgb '{}'\n",
                   (c + end) / du, (c + end) / du, t.brittle_break.ends_window ? "#c0392b" : "#e67e22");
  s += fmt::format("plot $raw{0} u 1:2 w p pt 7 ps 0.25 lc rgb '#9a9a9a', $line{0} u 1:2 w l lw 1.2 lc rgb '#c0392b'",
                   n);
  if (!window.empty()) s += fmt::format(", $win{} u 1:2 w p pt 7 ps 0.3 lc rgb '#1f4e9c'", n);
  s += fmt::format(", $line{} every ::0::0 u 1:2 w p pt 9 ps 1.4 lc rgb '#2e8b57'\n", n);
  return s;
}

// The records of the cyclic tests of one group from contact, net of the tare,
// one datablock per branch kind (branches apart by blank lines).
std::string branches_panel(const CompressionData& d, const std::vector<std::size_t>& tests, std::size_t g) {
  const char* names[] = {"load", "hold", "unload"};
  const char* colours[] = {"#1f4e9c", "#e67e22", "#2e8b57"};
  const char* titles[] = {"loading", "hold", "unloading"};
  std::vector<std::vector<double>> rows[3];
  for (std::size_t i : tests) {
    const CompressionTest& t = d.tests[i];
    for (const fit::Branch& b : t.branches) {
      auto& r = rows[static_cast<int>(b.kind)];
      for (std::size_t j = b.begin; j <= b.end && j < t.raw_displacement.size(); ++j)
        r.push_back({(t.raw_displacement[j] - t.contact.displacement) / d.units.displacement_to_si,
                     (t.raw_force[j] - t.contact.tare) / d.units.force_to_si});
      r.emplace_back();  // a blank line: the next branch is drawn apart
    }
  }
  std::string s, plot;
  for (int k = 0; k < 3; ++k) {
    if (rows[k].empty()) continue;
    const std::string name = fmt::format("{}{}", names[k], g);
    s += datablock(name, rows[k]);
    plot += fmt::format("{}${} u 1:2 w l lw 1.2 lc rgb '{}' t '{}'", plot.empty() ? "plot " : ", ", name, colours[k],
                        titles[k]);
  }
  s += fmt::format("set title {} font ',10'\nset xlabel {}\nset ylabel {}\nset key top left\nset format y '%g'\n",
                   quote(fmt::format("{} {:g}{}: {} cyclic test{}", percent(d) ? "w =" : "x =",
                                     water_out(d, d.groups[g].x), percent(d) ? " %" : "", tests.size(),
                                     tests.size() == 1 ? "" : "s")),
                   quote(fmt::format("displacement from contact [{}]", unit_of(d.units.displacement))),
                   quote(fmt::format("net force [{}]", unit_of(d.units.force))));
  return s + plot + "\n";
}

// Loading and unloading stiffness of every cyclic test against the cycle
// number, as a ratio to the test's first loading stiffness (tests of all water
// contents on one scale), the mean per cycle and the tolerance band around 1.
std::string stiffness_panel(const CompressionData& d) {
  const std::size_t cycles = d.cycles.cycles;
  std::vector<std::vector<double>> load, unload, mean_load, mean_unload;
  std::vector<double> sum_l(cycles, 0.0), sum_u(cycles, 0.0), n_l(cycles, 0.0), n_u(cycles, 0.0);
  for (const CompressionTest& t : d.tests) {
    if (t.cycles.size() < 2 || !(t.cycles.front().loading > 0.0)) continue;
    const double first = t.cycles.front().loading;
    for (std::size_t n = 0; n < t.cycles.size() && n < cycles; ++n) {
      const double cycle = static_cast<double>(n + 1), l = t.cycles[n].loading / first,
                   u = t.cycles[n].unloading / first;
      if (std::isfinite(l)) load.push_back({cycle - 0.08, l}), sum_l[n] += l, n_l[n] += 1.0;
      if (std::isfinite(u)) unload.push_back({cycle + 0.08, u}), sum_u[n] += u, n_u[n] += 1.0;
    }
  }
  for (std::size_t n = 0; n < cycles; ++n) {
    if (n_l[n] > 0) mean_load.push_back({static_cast<double>(n + 1), sum_l[n] / n_l[n]});
    if (n_u[n] > 0) mean_unload.push_back({static_cast<double>(n + 1), sum_u[n] / n_u[n]});
  }
  const auto& c = d.cycles;
  const std::string title = fmt::format(
      "stiffness through the cycles (within {:g} %):\nloading {}, unloading {}; unloading / loading {:.3f}{}",
      100.0 * c.tolerance, c.loading_constant ? "constant" : "NOT constant",
      c.unloading_constant ? "constant" : "NOT constant", c.unloading_to_loading,
      c.unloading_differs ? ": differs" : "");
  std::string s = fmt::format(
      "set title {} font ',10'\nset xlabel 'cycle'\nset ylabel 'k_n / k_{{loading, 1}} of the test'\n"
      "set key below font ',8'\nset xtics 1\nset xrange [0.5:{:.10g}]\nset format y '%g'\n",
      quote(title), static_cast<double>(cycles) + 0.5);
  std::string plot = fmt::format("plot {0:.10g} w l lc rgb '#bbbbbb' dt 2 t '1 {{/Symbol \\261}} tolerance', "
                                 "{1:.10g} w l lc rgb '#bbbbbb' dt 2 notitle",
                                 1.0 + c.tolerance, 1.0 - c.tolerance);
  const auto add = [&](const std::string& name, const std::vector<std::vector<double>>& rows, const std::string& style) {
    if (rows.empty()) return;
    s += datablock(name, rows);
    plot += fmt::format(", ${} u 1:2 {}", name, style);
  };
  add("kload", load, "w p pt 7 ps 0.5 lc rgb '#1f4e9c' t 'loading, per test'");
  add("kunload", unload, "w p pt 6 ps 0.5 lc rgb '#2e8b57' t 'unloading, per test'");
  add("mload", mean_load, "w lp pt 5 lw 2 lc rgb '#1f4e9c' t 'loading, mean'");
  add("munload", mean_unload, "w lp pt 4 lw 2 dt 2 lc rgb '#2e8b57' t 'unloading, mean'");
  return s + plot + "\n";
}

}  // namespace

std::string curves_figure_name(const CompressionData& d, std::size_t g) {
  return fmt::format("curves_{}{:g}.png", percent(d) ? "w" : "x", water_out(d, d.groups[g].x));
}

void plot_group_curves(const std::filesystem::path& out, const CompressionData& d, std::size_t g) {
  const auto& tests = d.groups[g].tests;
  const auto [rows, columns] = grid(tests.size(), 5);
  std::string body = fmt::format(
      "set multiplot layout {},{} title {} font ',11'\nset grid\nset key off\nset xlabel {} font ',9'\n"
      "set ylabel {} font ',9'\nset tics font ',8'\n",
      rows, columns,
      quote(fmt::format("{} {:g}{}: readings as read (grey), window points (blue), contact (green), window end "
                        "(orange; red: a break), the test's line",
                        percent(d) ? "w =" : "x =", water_out(d, d.groups[g].x), percent(d) ? " %" : "")),
      quote(fmt::format("displacement [{}]", unit_of(d.units.displacement))),
      quote(fmt::format("force [{}]", unit_of(d.units.force))));
  for (std::size_t i : tests) body += curve_panel(d, i);
  body += "unset multiplot\n";
  render(out, body, static_cast<int>(60 + 300 * columns), static_cast<int>(70 + 250 * rows));
}

void plot_cycles(const std::filesystem::path& out, const CompressionData& d) {
  std::vector<std::pair<std::size_t, std::vector<std::size_t>>> groups;  // group, its cyclic tests
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    std::vector<std::size_t> cyclic;
    for (std::size_t i : d.groups[g].tests)
      if (d.tests[i].cycles.size() >= 2) cyclic.push_back(i);
    if (!cyclic.empty()) groups.emplace_back(g, cyclic);
  }
  const auto [rows, columns] = grid(groups.size() + 1, 3);
  std::string body = fmt::format("set multiplot layout {},{}\nset grid\nset tics font ',8'\n", rows, columns);
  for (const auto& [g, tests] : groups) body += branches_panel(d, tests, g);
  body += stiffness_panel(d);
  body += "unset multiplot\n";
  render(out, body, static_cast<int>(60 + 440 * columns), static_cast<int>(60 + 360 * rows));
}

std::vector<std::string> write_record_figures(const io::OutputDir& out, const CompressionData& d) {
  std::vector<std::string> names;
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    names.push_back(curves_figure_name(d, g));
    plot_group_curves(out.path(names.back()), d, g);
  }
  if (d.cycles.tests > 0) {
    names.push_back("cycles.png");
    plot_cycles(out.path(names.back()), d);
  }
  return names;
}

}  // namespace swelldem::report
