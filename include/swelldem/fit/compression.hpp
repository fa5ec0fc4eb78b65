// fit/compression.hpp — single-particle compression tests → apparent stiffness → groups.
//
// First stage of the stiffness fitter (paper appendix). Lab files are read
// through the strict io layer (io/table.hpp, io/columns.hpp); units come from
// the headers and are converted to SI once, here. Each test gets its apparent
// stiffness k̃ = Σ F δ / Σ δ² (least squares line through the origin over
// 0 < δ ≤ window), normalised by its diameter, k = k̃ / (2 r̄), and a centred
// R². Tests are grouped by water content (fraction). The raw points are kept
// so the global fit can use them.
//
// Two layouts are read, told apart by a `file` column:
//   long format  one file, one row per sample point: test id, water content
//                (x or w in %), displacement, force, optional diameter;
//   manifest     one row per test: test id, water content, optional diameter
//                and `file`, the path (relative to the manifest) of that
//                test's own file, which holds a displacement and a force
//                column as a testing machine writes them (metadata lines, a
//                units row, `;` and decimal commas are all accepted).
//                Each test file's sha256 is kept with its test, so a result
//                can name every file it was made from, not only the manifest.
// With a manifest, the reading options (separator, decimal mark, header row)
// apply to the test files; the manifest itself is always detected.
//
// Usage:
//   swelldem::fit::CompressionOptions opt;          // window 25 µm
//   auto data = swelldem::fit::read_compression_csv("tests.csv", opt);
//   for (const auto& g : data.groups) ... g.x, g.mean, g.sd, g.count
//
// make_compression_data() does the same from tests built in memory (the
// synthetic generator, tests), so there is one code path for the numbers.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "swelldem/error.hpp"
#include "swelldem/fit/contact.hpp"
#include "swelldem/fit/cycles.hpp"
#include "swelldem/io/table.hpp"

namespace swelldem::fit {

// Which readings of a cyclic test give its stiffness k for eq. 2: the first
// loading branch (the virgin curve, as for a test that only loads), or the
// mean of the loading stiffness of its cycles.
enum class CyclicStiffness { first_loading, mean_loading };
std::string to_string(CyclicStiffness c);
CyclicStiffness parse_cyclic_stiffness(const std::string& s);  // "first" | "mean"

struct CompressionOptions {
  double window = 25e-6;   // m: points with 0 < δ ≤ window enter the stiffness (δ from contact)
  double diameter = 0.0;   // m: diameter for tests without one (0 = none given)
  io::ReadOptions input;   // separator, decimal mark, header row, --column mappings
  ContactOptions contact;  // contact, tare and noise from the readings (fit/contact.hpp)
  CyclicStiffness cyclic = CyclicStiffness::first_loading;
  double cycle_tolerance = 0.05;  // relative: stiffness "constant through the cycles" within this
};

// Canonical column names (swelldem's spelling, whatever the file wrote), so
// results can be shown back in the file's units.
struct CompressionUnits {
  std::string water = "x";                 // "x" or "w_percent"
  double water_to_si = 1.0;                // 1 or 0.01
  std::string displacement = "displacement_m";
  double displacement_to_si = 1.0;
  std::string force = "force_N";
  double force_to_si = 1.0;
  std::string diameter;                    // empty: no diameter column
  double diameter_to_si = 1.0;
};

struct CompressionTest {
  std::string id;
  double x = 0.0;                    // water content, fraction
  double diameter = 0.0;             // m (2 r̄)
  bool diameter_given = true;        // false: taken from options or the file mean
  // As read: every reading, file order. After make_compression_data(): the
  // points the stiffness is measured on (fit/test_curve.hpp): the first
  // loading branch up to a break, displacement from contact, force net of the
  // tare; the readings as read are then in raw_*.
  std::vector<double> displacement;  // m
  std::vector<double> force;         // N
  std::vector<long> line;            // file line of each point (0: not from a file)
  std::string file;                  // file holding the points ("" when built in memory)
  std::string sha256;                // of `file`'s bytes when it is the test's own file (a manifest's);
                                     // "" for a long file's tests (CompressionData::sha256) and in memory
  long source_line = 0;              // line of CompressionData::file defining the test: its first row,
                                     // or its manifest row (0: not from a file)

  // Filled by make_compression_data():
  std::vector<double> raw_displacement, raw_force;  // every reading as read (SI, file order)
  std::vector<long> raw_line;
  std::vector<Branch> branches;      // of the raw readings; one loading branch for a test that only loads
  Contact contact;                   // tare, noise and the reading at contact
  Break brittle_break;               // a force drop on the first loading branch (the points end before it)
  std::vector<Cycle> cycles;         // per cycle, when the displacement turns back (empty otherwise)
  std::size_t n_window = 0;          // points with 0 < δ ≤ window
  double sum_dd = 0.0;               // Σ δ² over the window (m²)
  double sum_fd = 0.0;               // Σ F δ over the window (N m)
  double apparent_stiffness = 0.0;   // k̃ = Σ F δ / Σ δ² (N/m)
  double stiffness = 0.0;            // k = k̃ / (2 r̄) (N/m²)
  double r2 = 0.0;                   // centred R² of the line through the origin
  double residual_ss = 0.0;          // Σ (F − k̃ δ)² over the window (N²)
  std::size_t group = 0;             // index into CompressionData::groups
};

struct CompressionGroup {
  double x = 0.0;                    // water content, fraction
  std::vector<std::size_t> tests;    // indices into CompressionData::tests
  std::size_t count = 0;
  double mean = 0.0;                 // mean k (N/m²)
  double sd = 0.0;                   // sample standard deviation of k (0 if count < 2)
  double se = 0.0;                   // sd / √count
  double median = 0.0;
  double mad_sd = 0.0;               // 1.4826 · median |k − median|: a robust sd
};

// The statistics a group holds, of a non-empty set of values: the mean, the
// sample standard deviation (n − 1 in the denominator; 0 for one value), the
// standard error sd / √n, the median (the mean of the middle two for an even
// count) and the robust sd 1.4826 · median |v − median|.
struct GroupStatistics {
  double mean = 0.0;
  double sd = 0.0;
  double se = 0.0;
  double median = 0.0;
  double mad_sd = 0.0;
};
GroupStatistics group_statistics(const std::vector<double>& values);

// The group of the given tests (indices into `tests`, kept in the order given)
// at water content x, with the statistics of their stiffnesses: the groups as
// read, and the subsets of them a fit keeps, are summarised alike.
CompressionGroup summarise_group(const std::vector<CompressionTest>& tests, double x,
                                 const std::vector<std::size_t>& members);

struct CompressionData {
  std::string file;                  // as given ("" when built in memory): the long file or the manifest
  std::string sha256;                // of that file's bytes ("" when built in memory)
  bool manifest = false;             // true: each test's points come from CompressionTest::file
  CompressionUnits units;
  Location water_column;             // header cell of the water-content column, for messages
  double window = 25e-6;
  std::vector<CompressionTest> tests;   // order of first appearance in the file
  std::vector<CompressionGroup> groups; // sorted by x
  ContactOptions contact;               // as used
  CyclicStiffness cyclic = CyclicStiffness::first_loading;
  CycleSummary cycles;                  // loading and unloading stiffness through the cycles

  std::size_t n_points_window() const;
};

// True for a point that enters the stiffness: 0 < δ ≤ window. The edge is
// taken to 1e-9 relative, so 25 µm written as 0.025 mm is in the window too.
inline bool in_window(double displacement, double window) {
  return displacement > 0.0 && displacement <= window * (1.0 + 1e-9);
}

// Reads a compression-test CSV or a manifest. Roles (io/columns.hpp; the
// --column ROLE in brackets), any of the names, with a unit where one is due:
//   test id      [test_id]  test_id, test id, test, sample, sample_id, specimen
//   water        [x]        x, a fraction; or [w_percent] w, water content, moisture
//                           content, moisture, in % (w_percent, "w (%)")
//   displacement            displacement, extension, deflection, position; m, mm, um
//   force                   force, load; N, mN
//   diameter (optional)     diameter, particle diameter; m, mm, um. Empty cells are
//                           allowed when all cells of a test are empty.
//   file (manifest)         file, filename, file name
// Other columns are ignored. Refuses a force that is zero over a test's whole
// window (no stiffness can be measured). Throws InputError with file:line:column.
CompressionData read_compression_csv(const std::string& path, const CompressionOptions& options);
// The same for text in memory; `name` is used in messages, and a manifest's
// relative paths are taken from its folder.
CompressionData parse_compression_csv(const std::string& text, const std::string& name,
                                      const CompressionOptions& options);

// Every file the data was read from: the long file or the manifest, then each
// test file a manifest names (once each), for an output folder to keep clear of.
std::vector<std::string> input_files(const CompressionData& data);

// The ROLE words of --column for a compression-test file or manifest.
std::vector<std::string> compression_column_roles();

// Computes per-test stiffness, R² and the groups for tests given in SI.
// Refuses tests with fewer than 2 points in the window and tests without a
// diameter when neither options.diameter nor another test's diameter exists.
CompressionData make_compression_data(std::vector<CompressionTest> tests, const CompressionOptions& options);

}  // namespace swelldem::fit
