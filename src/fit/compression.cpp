#include "swelldem/fit/compression.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <optional>

#include <fmt/format.h>

#include "swelldem/fit/test_curve.hpp"
#include "swelldem/io/columns.hpp"
#include "swelldem/io/input_file.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/io/units.hpp"

namespace swelldem::fit {
namespace {

using io::ResolvedColumn;
using io::Role;

const Role kTestId{"test_id", "test id", {"test_id", "test id", "test", "sample", "sample_id", "sample id", "specimen"},
                   {}, std::nullopt, true, false};
const Role kWaterX{"x", "water content x (fraction)", {"x"}, io::kFractionUnits, 1.0, false, true};
const Role kWaterPercent{"w_percent", "water content w (%)", {"w", "water content", "moisture content", "moisture"},
                         io::kPercentUnits, std::nullopt, false, true};
const Role kDisplacement{"displacement", "displacement", {"displacement", "extension", "deflection", "position"},
                         io::kLengthUnits, std::nullopt, true, false};
const Role kForce{"force", "force", {"force", "load"}, io::kForceUnits, std::nullopt, true, false};
const Role kDiameter{"diameter", "diameter", {"diameter", "particle diameter"}, io::kLengthUnits, std::nullopt, false,
                     false};
const Role kFile{"file", "test file", {"file", "filename", "file name"}, {}, std::nullopt, false, false};

const char* kExpected =
    "expected a names row with a test id (test_id), the water content (x or w_percent), the displacement "
    "(displacement_um, 'Extension (mm)', ...), the force (force_N, 'Load [N]', ...) and optionally the diameter; "
    "or a manifest with test_id, x or w_percent and file";
const char* kExpectedTestFile =
    "expected a names row with the displacement (displacement_um, 'Extension (mm)', ...) and the force "
    "(force_N, 'Load [N]', ...)";

const std::vector<Role>& all_roles() {
  static const std::vector<Role> roles{kTestId, kWaterX, kWaterPercent, kDisplacement, kForce, kDiameter, kFile};
  return roles;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Location header_cell(const io::Table& t, const ResolvedColumn& c) {
  return c.present() ? Location{t.file, t.header_line, c.index + 1L, c.header} : Location{t.file, t.header_line, 0, ""};
}

// Where the refusals made after reading point: the columns of a test's file.
struct TestPlace {
  Location displacement;  // file and column of the displacements (line: per point)
  Location force;
  Location diameter;      // file, line and column where the test's diameter is (or would be) given
};

// The water-content column: x (fraction) or w in percent, exactly one of them.
struct Water {
  ResolvedColumn column;
  bool percent = false;
};

Water pick_water(const io::Table& t, const ResolvedColumn& x, const ResolvedColumn& w) {
  if (x.present() && w.present())
    throw InputError(header_cell(t, x.index > w.index ? x : w),
                     fmt::format("the water content is given twice, as '{}' and '{}': keep one column", w.header,
                                 x.header));
  if (!x.present() && !w.present())
    throw InputError(Location{t.file, t.header_line, 0, ""},
                     fmt::format("no column for the water content: expected x ({}) or w_percent ({}), or one mapped "
                                 "with --column x=HEADER or --column w_percent=HEADER",
                                 io::describe(kWaterX), io::describe(kWaterPercent)));
  return x.present() ? Water{x, false} : Water{w, true};
}

// x (fraction) of a row; percentages are divided by 100 so 4.05 % and 0.0405 read alike.
double water_of(const io::Table& t, std::size_t r, const Water& w) {
  const double raw = t.number(r, w.column.index);
  if (raw < 0.0) throw InputError(t.at(r, w.column.index), fmt::format("water content {} is negative", raw));
  return w.percent ? raw / 100.0 : raw * w.column.to_si;
}

// Diameter of a row in m; nullopt for an empty cell (or no diameter column).
std::optional<double> diameter_of(const io::Table& t, std::size_t r, const ResolvedColumn& c) {
  if (!c.present() || t.rows[r][static_cast<std::size_t>(c.index)].empty()) return std::nullopt;
  const double v = t.number(r, c.index);
  if (!(v > 0.0)) throw InputError(t.at(r, c.index), fmt::format("diameter {} must be positive", v));
  return v * c.to_si;
}

// One sample point (displacement, force) of row r, in SI, appended to the test.
void add_point(const io::Table& t, std::size_t r, const ResolvedColumn& d, const ResolvedColumn& f,
               CompressionTest& test) {
  const double d_raw = t.number(r, d.index);
  if (d_raw < 0.0)
    throw InputError(t.at(r, d.index),
                     fmt::format("displacement {} is negative: displacements are measured from first contact", d_raw));
  const double f_raw = t.number(r, f.index);  // below zero: judged against the noise (fit/test_curve.hpp)
  test.displacement.push_back(d_raw * d.to_si);
  test.force.push_back(f_raw * f.to_si);
  test.line.push_back(t.row_line[r]);
}

CompressionUnits units_of(const Water& w, const ResolvedColumn& d, const ResolvedColumn& f, const ResolvedColumn& dia) {
  CompressionUnits u;
  u.water = w.percent ? "w_percent" : "x";
  u.water_to_si = w.percent ? 0.01 : 1.0;
  u.displacement = "displacement_" + d.unit;
  u.displacement_to_si = d.to_si;
  u.force = "force_" + f.unit;
  u.force_to_si = f.to_si;
  if (dia.present()) {
    u.diameter = "diameter_" + dia.unit;
    u.diameter_to_si = dia.to_si;
  }
  return u;
}

CompressionData compute(std::vector<CompressionTest> tests, const CompressionOptions& options,
                        const std::vector<TestPlace>& places);

// A test's rows agree on the water content and the diameter.
void check_same_test(const io::Table& t, std::size_t r, const Water& w, const ResolvedColumn& dia,
                     const CompressionTest& test, double x, const std::optional<double>& d, long diameter_line) {
  if (x != test.x)
    throw InputError(t.at(r, w.column.index),
                     fmt::format("water content of test '{}' changes within the test ({} here, {} at line {}): "
                                 "one test has one water content",
                                 test.id, t.rows[r][static_cast<std::size_t>(w.column.index)],
                                 w.percent ? test.x * 100.0 : test.x, test.source_line));
  if (d.has_value() != test.diameter_given)
    throw InputError(t.at(r, dia.index),
                     fmt::format("test '{}' has a diameter on some rows and an empty diameter cell on others "
                                 "(the test starts at line {}): give it on every row or on none",
                                 test.id, test.source_line));
  if (d && *d != test.diameter)
    throw InputError(t.at(r, dia.index), fmt::format("diameter of test '{}' changes within the test (was given at "
                                                     "line {})",
                                                     test.id, diameter_line));
}

// Long format: one row per sample point, tests told apart by their id.
CompressionData read_long(io::Table& t, const CompressionOptions& o) {
  const auto cols = io::resolve_columns(t, {kTestId, kWaterX, kWaterPercent, kDisplacement, kForce, kDiameter},
                                        o.input.columns);
  const ResolvedColumn &id_col = cols[0], &d_col = cols[3], &f_col = cols[4], &dia_col = cols[5];
  const Water water = pick_water(t, cols[1], cols[2]);
  std::vector<CompressionTest> tests;
  std::vector<TestPlace> places;
  std::map<std::string, std::size_t> index;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& id = t.rows[r][static_cast<std::size_t>(id_col.index)];
    if (id.empty()) throw InputError(t.at(r, id_col.index), "empty test id: every row must name its test");
    const double x = water_of(t, r, water);
    const std::optional<double> dia = diameter_of(t, r, dia_col);
    auto [it, inserted] = index.try_emplace(id, tests.size());
    if (inserted) {
      CompressionTest test;
      test.id = id;
      test.x = x;
      test.diameter = dia.value_or(0.0);
      test.diameter_given = dia.has_value();
      test.file = t.file;
      test.source_line = t.row_line[r];
      tests.push_back(std::move(test));
      places.push_back({header_cell(t, d_col), header_cell(t, f_col), header_cell(t, dia_col)});
      places.back().diameter.line = t.row_line[r];
    }
    CompressionTest& test = tests[it->second];
    check_same_test(t, r, water, dia_col, test, x, dia, places[it->second].diameter.line);
    add_point(t, r, d_col, f_col, test);
  }
  CompressionData data = compute(std::move(tests), o, places);
  data.file = t.file;
  data.units = units_of(water, d_col, f_col, dia_col);
  data.water_column = header_cell(t, water.column);
  return data;
}

// A manifest's test file: its displacement and force columns and its sha256, read into `test`.
void read_test_file(const std::string& path, const CompressionOptions& o, CompressionTest& test, TestPlace& place,
                    ResolvedColumn& d_col, ResolvedColumn& f_col) {
  const std::string bytes = io::read_input_file(path, "compression-test file");
  test.sha256 = io::sha256_bytes(bytes);  // of the bytes parsed here
  io::Table t = io::parse_csv(bytes, path, o.input, kExpectedTestFile);
  const auto cols = io::resolve_columns(t, {kDisplacement, kForce}, o.input.columns);
  d_col = cols[0];
  f_col = cols[1];
  for (std::size_t r = 0; r < t.rows.size(); ++r) add_point(t, r, d_col, f_col, test);
  place.displacement = header_cell(t, d_col);
  place.force = header_cell(t, f_col);
}

// The test file a manifest row names, resolved against the manifest's folder;
// a missing, unreadable or repeated file is refused at the manifest's cell.
std::string test_file_of(const io::Table& m, std::size_t r, int col, std::map<std::string, long>& seen) {
  const std::string& cell = m.rows[r][static_cast<std::size_t>(col)];
  if (cell.empty()) throw InputError(m.at(r, col), "empty file name: every manifest row names its test's file");
  std::filesystem::path p(cell);
  if (p.is_relative()) p = std::filesystem::path(m.file).parent_path() / p;
  const std::string path = p.lexically_normal().string();
  if (const auto problem = io::input_file_problem(path))
    throw InputError(m.at(r, col), fmt::format("cannot open the test file '{}' ({}): {}", cell, path, *problem));
  const auto [it, inserted] = seen.try_emplace(std::filesystem::weakly_canonical(path).string(), m.row_line[r]);
  if (!inserted)
    throw InputError(m.at(r, col), fmt::format("the test file '{}' is already listed at line {}", cell, it->second));
  return path;
}

// Manifest: one row per test (id, water content, optional diameter, file).
CompressionData read_manifest(io::Table& m, const CompressionOptions& o) {
  const auto cols = io::resolve_columns(m, {kTestId, kWaterX, kWaterPercent, kDiameter, kFile}, o.input.columns);
  const ResolvedColumn &id_col = cols[0], &dia_col = cols[3], &file_col = cols[4];
  const Water water = pick_water(m, cols[1], cols[2]);
  std::vector<CompressionTest> tests;
  std::vector<TestPlace> places;
  std::map<std::string, long> ids, files;
  ResolvedColumn d_col, f_col;
  CompressionUnits units;
  for (std::size_t r = 0; r < m.rows.size(); ++r) {
    CompressionTest test;
    test.id = m.rows[r][static_cast<std::size_t>(id_col.index)];
    if (test.id.empty()) throw InputError(m.at(r, id_col.index), "empty test id: every manifest row names its test");
    if (const auto [it, inserted] = ids.try_emplace(test.id, m.row_line[r]); !inserted)
      throw InputError(m.at(r, id_col.index),
                       fmt::format("test '{}' is already listed at line {}: one row per test", test.id, it->second));
    test.x = water_of(m, r, water);
    const std::optional<double> dia = diameter_of(m, r, dia_col);
    test.diameter = dia.value_or(0.0);
    test.diameter_given = dia.has_value();
    test.source_line = m.row_line[r];
    test.file = test_file_of(m, r, file_col.index, files);
    TestPlace place{{}, {}, header_cell(m, dia_col)};
    place.diameter.line = m.row_line[r];
    read_test_file(test.file, o, test, place, d_col, f_col);
    if (r == 0) units = units_of(water, d_col, f_col, dia_col);
    tests.push_back(std::move(test));
    places.push_back(place);
  }
  CompressionData data = compute(std::move(tests), o, places);
  data.file = m.file;
  data.manifest = true;
  data.units = units;
  data.water_column = header_cell(m, water.column);
  return data;
}

// The table of `text` when it is a manifest (it has a `file` column), read with
// detection only: the reading options are for its test files.
std::optional<io::Table> as_manifest(const std::string& text, const std::string& name, const CompressionOptions& o) {
  std::vector<io::ColumnMapping> file_mapping;
  for (const auto& m : o.input.columns)
    if (m.role == kFile.key) file_mapping.push_back(m);
  try {
    io::Table t = io::parse_csv(text, name, {}, kExpected);
    if (io::resolve_columns(t, {kFile}, file_mapping)[0].present()) return t;
  } catch (const InputError&) {
    // Not readable as a manifest: the long-format reading says why.
  }
  if (!file_mapping.empty()) {
    io::Table t = io::parse_csv(text, name, {}, kExpected);
    io::resolve_columns(t, {kFile}, file_mapping);  // refuses the missing mapped column
  }
  return std::nullopt;
}

}  // namespace

std::string to_string(CyclicStiffness c) { return c == CyclicStiffness::first_loading ? "first" : "mean"; }

CyclicStiffness parse_cyclic_stiffness(const std::string& s) {
  if (s == "first") return CyclicStiffness::first_loading;
  if (s == "mean") return CyclicStiffness::mean_loading;
  throw InputError(fmt::format("unknown cyclic stiffness '{}': expected first or mean", s));
}

std::vector<std::string> compression_column_roles() {
  std::vector<std::string> keys;
  for (const auto& r : all_roles()) keys.push_back(r.key);
  return keys;
}

std::vector<std::string> input_files(const CompressionData& data) {
  std::vector<std::string> files;
  if (!data.file.empty()) files.push_back(data.file);
  for (const auto& t : data.tests)
    if (!t.file.empty() && std::find(files.begin(), files.end(), t.file) == files.end()) files.push_back(t.file);
  return files;
}

std::size_t CompressionData::n_points_window() const {
  std::size_t n = 0;
  for (const auto& t : tests) n += t.n_window;
  return n;
}

CompressionData parse_compression_csv(const std::string& text, const std::string& name,
                                      const CompressionOptions& options) {
  io::check_mapping_roles(options.input.columns, all_roles());
  if (auto manifest = as_manifest(text, name, options)) return read_manifest(*manifest, options);
  io::Table table = io::parse_csv(text, name, options.input, kExpected);
  return read_long(table, options);
}

CompressionData read_compression_csv(const std::string& path, const CompressionOptions& options) {
  const std::string bytes = io::read_input_file(path, "compression-test CSV");
  CompressionData data = parse_compression_csv(bytes, path, options);
  data.sha256 = io::sha256_bytes(bytes);  // of the bytes parsed
  return data;
}

namespace {

void check_options(const CompressionOptions& options) {
  if (!(options.window > 0.0) || !std::isfinite(options.window))
    throw InputError(fmt::format("the displacement window must be positive (got {} m)", options.window));
  if (options.diameter < 0.0 || !std::isfinite(options.diameter))
    throw InputError(fmt::format("the diameter must be positive (got {} m)", options.diameter));
  if (!(options.contact.threshold > 0.0) || !std::isfinite(options.contact.threshold))
    throw InputError(fmt::format("the contact threshold must be positive (got {} noise sd)", options.contact.threshold));
  if (options.contact.min_baseline < 2)
    throw InputError("at least 2 readings before contact are needed to estimate the noise");
  if (!(options.cycle_tolerance > 0.0 && options.cycle_tolerance < 1.0))
    throw InputError(fmt::format("the cycle tolerance must be in (0, 1), got {}", options.cycle_tolerance));
}

// Diameter of tests that do not give one: the value passed by the user, else
// the mean of the tests that give one.
void fill_diameters(std::vector<CompressionTest>& tests, const CompressionOptions& options,
                    const std::vector<TestPlace>& places) {
  double mean_dia = 0.0;
  std::size_t n_dia = 0;
  for (const auto& t : tests)
    if (t.diameter_given) {
      mean_dia += t.diameter;
      ++n_dia;
    }
  if (n_dia > 0) mean_dia /= static_cast<double>(n_dia);
  for (std::size_t i = 0; i < tests.size(); ++i) {
    CompressionTest& t = tests[i];
    if (t.diameter_given) continue;
    if (options.diameter > 0.0)
      t.diameter = options.diameter;
    else if (n_dia > 0)
      t.diameter = mean_dia;
    else
      throw InputError(places.empty() ? Location{} : places[i].diameter,
                       fmt::format("test '{}' has no diameter: there are no diameter values and no --diameter-um "
                                   "was given; k = k̃/(2r) needs one",
                                   t.id));
  }
}

Location at_line(Location where, long line) {
  where.line = line;
  return where;
}

// k̃, k and R² of one test from its points in the window.
void test_stiffness(CompressionTest& t, double window, const TestPlace* place) {
  double sdd = 0.0, sfd = 0.0, sf = 0.0, sff = 0.0;
  std::size_t n = 0;
  long first = 0;
  for (std::size_t j = 0; j < t.displacement.size(); ++j) {
    const double d = t.displacement[j];
    if (!in_window(d, window)) continue;
    const double f = t.force[j];
    sdd += d * d;
    sfd += f * d;
    sf += f;
    sff += f * f;
    if (n++ == 0 && j < t.line.size()) first = t.line[j];
  }
  const long line = t.line.empty() ? 0 : t.line.front();
  if (n < 2)
    throw InputError(place != nullptr ? at_line(place->displacement, line) : Location{},
                     fmt::format("test '{}' has {} point{} with 0 < displacement <= {:g} um (the window); at "
                                 "least 2 are needed for its stiffness",
                                 t.id, n, n == 1 ? "" : "s", window * 1e6));
  if (!(sfd > 0.0))
    throw InputError(place != nullptr ? at_line(place->force, first) : Location{},
                     fmt::format("test '{}' has zero force at every point with 0 < displacement <= {:g} um (the "
                                 "window): no stiffness can be measured from it (no contact, or a load cell not "
                                 "recording?)",
                                 t.id, window * 1e6));
  t.n_window = n;
  t.sum_dd = sdd;
  t.sum_fd = sfd;
  t.apparent_stiffness = sfd / sdd;                 // k̃ = Σ F δ / Σ δ² (paper appendix)
  t.stiffness = t.apparent_stiffness / t.diameter;  // k = k̃ / (2 r̄) (paper appendix)
  // Σ (F − k̃ δ)² = Σ F² − k̃ Σ F δ at the least-squares slope.
  t.residual_ss = std::max(0.0, sff - t.apparent_stiffness * sfd);
  const double ss_tot = sff - sf * sf / static_cast<double>(n);
  t.r2 = ss_tot > 0.0 ? 1.0 - t.residual_ss / ss_tot : 1.0;
}

// Groups: tests with the same water content (equal to 1e-9 relative, so 4.05 %
// and 0.0405 written by different tools still meet), with their statistics.
void make_groups(CompressionData& data) {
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
    std::vector<std::size_t> members = std::move(g.tests);
    std::sort(members.begin(), members.end());
    g = summarise_group(data.tests, g.x, members);
  }
}

// --cyclic mean: k is the mean loading stiffness of the test's cycles.
void mean_loading(CompressionTest& t) {
  double s = 0, n = 0;
  for (const Cycle& c : t.cycles)
    if (std::isfinite(c.loading)) s += c.loading, n += 1;
  if (n > 0) t.stiffness = s / n;
}

CompressionData compute(std::vector<CompressionTest> tests, const CompressionOptions& options,
                        const std::vector<TestPlace>& places) {
  check_options(options);
  if (tests.empty()) throw InputError("no compression tests");
  for (std::size_t i = 0; i < tests.size(); ++i)
    prepare_test_curve(tests[i], options, places.empty() ? Location{} : places[i].force);
  fill_diameters(tests, options, places);
  std::vector<std::vector<Cycle>> cycles;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const TestPlace* place = places.empty() ? nullptr : &places[i];
    measure_cycles(tests[i], options);
    test_stiffness(tests[i], options.window, place);
    if (options.cyclic == CyclicStiffness::mean_loading && tests[i].cycles.size() > 1) mean_loading(tests[i]);
    cycles.push_back(tests[i].cycles);
  }
  CompressionData data;
  data.window = options.window;
  data.contact = options.contact;
  data.cyclic = options.cyclic;
  data.cycles = summarise_cycles(cycles, options.cycle_tolerance);
  data.tests = std::move(tests);
  make_groups(data);
  return data;
}

}  // namespace

CompressionData make_compression_data(std::vector<CompressionTest> tests, const CompressionOptions& options) {
  return compute(std::move(tests), options, {});
}

GroupStatistics group_statistics(const std::vector<double>& values) {
  GroupStatistics s;
  const double n = static_cast<double>(values.size());
  for (double v : values) s.mean += v;
  s.mean /= n;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = values.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  s.se = s.sd / std::sqrt(n);
  s.median = median_of(values);
  std::vector<double> dev;
  for (double v : values) dev.push_back(std::abs(v - s.median));
  s.mad_sd = 1.4826 * median_of(dev);
  return s;
}

CompressionGroup summarise_group(const std::vector<CompressionTest>& tests, double x,
                                 const std::vector<std::size_t>& members) {
  CompressionGroup g;
  g.x = x;
  g.tests = members;
  g.count = members.size();
  std::vector<double> k;
  for (std::size_t i : members) k.push_back(tests[i].stiffness);
  const GroupStatistics s = group_statistics(k);
  g.mean = s.mean;
  g.sd = s.sd;
  g.se = s.se;
  g.median = s.median;
  g.mad_sd = s.mad_sd;
  return g;
}

}  // namespace swelldem::fit
