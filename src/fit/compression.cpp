#include "swelldem/fit/compression.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include <fmt/format.h>

#include "swelldem/io/output.hpp"
#include "swelldem/io/table.hpp"

namespace swelldem::fit {
namespace {

const io::Quantity kTestId{"test id", "test_id", {{"test_id", 1.0}}, true};
const io::Quantity kWater{"water content", "", {{"x", 1.0}, {"w_percent", 0.01}}, true};
const io::Quantity kDisplacement{"displacement",
                                 "displacement",
                                 {{"displacement_um", 1e-6}, {"displacement_mm", 1e-3}, {"displacement_m", 1.0}},
                                 true};
const io::Quantity kForce{"force", "force", {{"force_N", 1.0}, {"force_mN", 1e-3}}, true};
const io::Quantity kDiameter{"diameter",
                             "diameter",
                             {{"diameter_um", 1e-6}, {"diameter_mm", 1e-3}, {"diameter_m", 1.0}},
                             false};

const char* kExpected =
    "expected columns: test_id; w_percent or x; displacement_um, displacement_mm or displacement_m; "
    "force_N or force_mN; optional diameter_um, diameter_mm or diameter_m";

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The table layer reports an empty file or a header-only file without a line;
// these two refusals are made here first so the message points at a line and
// says what the file should hold.
void check_not_empty(const std::string& text, const std::string& name) {
  long line = 0, last_nonblank = 0, nonblank = 0;
  std::istringstream in(text);
  std::string s;
  while (std::getline(in, s)) {
    ++line;
    if (s.find_first_not_of(" \t\r\n\xEF\xBB\xBF,") != std::string::npos) {
      ++nonblank;
      last_nonblank = line;
    }
  }
  if (nonblank == 0) throw InputError(Location{name, 1, 1, ""}, fmt::format("the file is empty; {}", kExpected));
  if (nonblank == 1)
    throw InputError(Location{name, last_nonblank + 1, 1, ""},
                     "the file has a header but no data rows: expected one row per sample point");
}

// Where the columns of a file are, so refusals made after reading can point at them.
struct Context {
  std::string file;
  long disp_col = 0;
  std::string disp_name;
  long dia_col = 0;
  std::string dia_name;
};

CompressionData compute(std::vector<CompressionTest> tests, const CompressionOptions& options, const Context& where);

}  // namespace

std::size_t CompressionData::n_points_window() const {
  std::size_t n = 0;
  for (const auto& t : tests) n += t.n_window;
  return n;
}

CompressionData parse_compression_csv(const std::string& text, const std::string& name,
                                      const CompressionOptions& options) {
  check_not_empty(text, name);
  const io::Table table = io::parse_csv(text, name);
  const io::ResolvedColumn id_col = io::resolve(table, kTestId);
  const io::ResolvedColumn w_col = io::resolve(table, kWater);
  const io::ResolvedColumn d_col = io::resolve(table, kDisplacement);
  const io::ResolvedColumn f_col = io::resolve(table, kForce);
  const io::ResolvedColumn dia_col = io::resolve(table, kDiameter);

  CompressionUnits units;
  units.water = w_col.name;
  units.water_to_si = w_col.to_si;
  units.displacement = d_col.name;
  units.displacement_to_si = d_col.to_si;
  units.force = f_col.name;
  units.force_to_si = f_col.to_si;
  if (dia_col.present()) {
    units.diameter = dia_col.name;
    units.diameter_to_si = dia_col.to_si;
  }

  std::vector<CompressionTest> tests;
  std::map<std::string, std::size_t> index;
  std::vector<long> first_line;             // line where each test starts
  std::vector<long> diameter_line;          // line where each test's diameter was first given (0: none)
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::string& id = table.rows[r][static_cast<std::size_t>(id_col.index)];
    if (id.empty()) throw InputError(table.at(r, id_col.index), "empty test_id: every row must name its test");
    // x and percentages: converted by division for percent so 4.05 % and 0.0405 read alike.
    const double w_raw = table.number(r, w_col.index);
    if (w_raw < 0.0)
      throw InputError(table.at(r, w_col.index), fmt::format("water content {} is negative", w_raw));
    const double x = w_col.name == "w_percent" ? w_raw / 100.0 : w_raw;
    const double d_raw = table.number(r, d_col.index);
    if (d_raw < 0.0)
      throw InputError(table.at(r, d_col.index),
                       fmt::format("displacement {} is negative: displacements are measured from first contact", d_raw));
    const double f_raw = table.number(r, f_col.index);
    if (f_raw < 0.0) throw InputError(table.at(r, f_col.index), fmt::format("force {} is negative", f_raw));

    double dia = 0.0;
    bool dia_given = false;
    if (dia_col.present() && !table.rows[r][static_cast<std::size_t>(dia_col.index)].empty()) {
      const double v = table.number(r, dia_col.index);
      if (!(v > 0.0))
        throw InputError(table.at(r, dia_col.index), fmt::format("diameter {} must be positive", v));
      dia = v * dia_col.to_si;
      dia_given = true;
    }

    auto [it, inserted] = index.try_emplace(id, tests.size());
    if (inserted) {
      CompressionTest t;
      t.id = id;
      t.x = x;
      t.diameter = dia;
      t.diameter_given = dia_given;
      tests.push_back(std::move(t));
      first_line.push_back(table.row_line[r]);
      diameter_line.push_back(dia_given ? table.row_line[r] : 0);
    }
    CompressionTest& t = tests[it->second];
    const std::size_t ti = it->second;
    if (x != t.x)
      throw InputError(table.at(r, w_col.index),
                       fmt::format("water content of test '{}' changes within the test ({} here, {} at line {}): "
                                   "one test has one water content",
                                   id, w_raw, t.x / w_col.to_si, first_line[ti]));
    if (!inserted && dia_given != t.diameter_given)
      throw InputError(table.at(r, dia_col.index),
                       fmt::format("test '{}' has a diameter on some rows and an empty diameter cell on others "
                                   "(the test starts at line {}): give it on every row or on none",
                                   id, first_line[ti]));
    if (dia_given && dia != t.diameter)
      throw InputError(table.at(r, dia_col.index),
                       fmt::format("diameter of test '{}' changes within the test (was given at line {})", id,
                                   diameter_line[ti]));
    t.displacement.push_back(d_raw * d_col.to_si);
    t.force.push_back(f_raw * f_col.to_si);
    t.line.push_back(table.row_line[r]);
  }

  const Context where{name, d_col.index + 1L, d_col.name, dia_col.present() ? dia_col.index + 1L : 0L,
                      dia_col.present() ? dia_col.name : ""};
  CompressionData data = compute(std::move(tests), options, where);
  data.file = name;
  data.units = units;
  data.water_column = Location{name, table.header_line, w_col.index + 1L, w_col.name};
  return data;
}

CompressionData read_compression_csv(const std::string& path, const CompressionOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(Location{path, 0, 0, ""}, "cannot open the file for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  CompressionData data = parse_compression_csv(buf.str(), path, options);
  data.sha256 = io::sha256_file(path);
  return data;
}

namespace {

CompressionData compute(std::vector<CompressionTest> tests, const CompressionOptions& options, const Context& where) {
  if (!(options.window > 0.0) || !std::isfinite(options.window))
    throw InputError(fmt::format("the displacement window must be positive (got {} m)", options.window));
  if (options.diameter < 0.0 || !std::isfinite(options.diameter))
    throw InputError(fmt::format("the diameter must be positive (got {} m)", options.diameter));
  if (tests.empty()) throw InputError("no compression tests");

  // Diameter of tests that do not give one (SPEC §2.2): the value passed by
  // the user, else the mean of the tests that give one.
  double mean_dia = 0.0;
  std::size_t n_dia = 0;
  for (const auto& t : tests)
    if (t.diameter_given) {
      mean_dia += t.diameter;
      ++n_dia;
    }
  if (n_dia > 0) mean_dia /= static_cast<double>(n_dia);
  for (auto& t : tests) {
    if (t.diameter_given) continue;
    if (options.diameter > 0.0)
      t.diameter = options.diameter;
    else if (n_dia > 0)
      t.diameter = mean_dia;
    else {
      throw InputError(Location{where.file, t.line.empty() ? 0 : t.line.front(), where.dia_col, where.dia_name},
                       fmt::format("test '{}' has no diameter: the file has no diameter_um, diameter_mm or "
                                          "diameter_m values and no --diameter-um was given; k = k̃/(2r) needs one",
                                          t.id));
    }
  }

  for (auto& t : tests) {
    double sdd = 0.0, sfd = 0.0, sf = 0.0, sff = 0.0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < t.displacement.size(); ++j) {
      const double d = t.displacement[j];
      if (!in_window(d, options.window)) continue;
      const double f = t.force[j];
      sdd += d * d;
      sfd += f * d;
      sf += f;
      sff += f * f;
      ++n;
    }
    if (n < 2) {
      const long line = t.line.empty() ? 0 : t.line.front();
      throw InputError(Location{where.file, line, where.disp_col, where.disp_name},
                       fmt::format("test '{}' has {} point{} with 0 < displacement <= {:g} um (the window); at "
                                   "least 2 are needed for its stiffness",
                                   t.id, n, n == 1 ? "" : "s", options.window * 1e6));
    }
    t.n_window = n;
    t.sum_dd = sdd;
    t.sum_fd = sfd;
    t.apparent_stiffness = sfd / sdd;  // k̃ = Σ F δ / Σ δ² (SPEC §2.1)
    t.stiffness = t.apparent_stiffness / t.diameter;  // k = k̃ / (2 r̄) (paper appendix)
    // Σ (F − k̃ δ)² = Σ F² − k̃ Σ F δ at the least-squares slope.
    t.residual_ss = std::max(0.0, sff - t.apparent_stiffness * sfd);
    const double ss_tot = sff - sf * sf / static_cast<double>(n);
    t.r2 = ss_tot > 0.0 ? 1.0 - t.residual_ss / ss_tot : 1.0;
  }

  CompressionData data;
  data.window = options.window;
  data.tests = std::move(tests);
  // Groups: tests with the same water content (equal to 1e-9 relative, so
  // 4.05 % and 0.0405 written by different tools still meet).
  std::vector<std::size_t> order(data.tests.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return data.tests[a].x < data.tests[b].x; });
  for (std::size_t i : order) {
    const double x = data.tests[i].x;
    if (data.groups.empty() || std::abs(x - data.groups.back().x) > 1e-9 * std::max(1.0, std::abs(x))) {
      CompressionGroup g;
      g.x = x;
      data.groups.push_back(g);
    }
    data.groups.back().tests.push_back(i);
    data.tests[i].group = data.groups.size() - 1;
  }
  for (auto& g : data.groups) {
    std::sort(g.tests.begin(), g.tests.end());
    g.count = g.tests.size();
    std::vector<double> k;
    for (std::size_t i : g.tests) k.push_back(data.tests[i].stiffness);
    double mean = 0.0;
    for (double v : k) mean += v;
    mean /= static_cast<double>(k.size());
    double ss = 0.0;
    for (double v : k) ss += (v - mean) * (v - mean);
    g.mean = mean;
    g.sd = k.size() > 1 ? std::sqrt(ss / static_cast<double>(k.size() - 1)) : 0.0;
    g.se = g.sd / std::sqrt(static_cast<double>(k.size()));
    g.median = median_of(k);
    std::vector<double> dev;
    for (double v : k) dev.push_back(std::abs(v - g.median));
    g.mad_sd = 1.4826 * median_of(dev);
  }
  return data;
}

}  // namespace

CompressionData make_compression_data(std::vector<CompressionTest> tests, const CompressionOptions& options) {
  return compute(std::move(tests), options, Context{});
}

}  // namespace swelldem::fit
