// Tests of fit/compression.hpp: the compression-test reader, apparent stiffness and groups.
#include "swelldem/fit/compression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/refusal.hpp"
#include "swelldem/error.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/io/output.hpp"

namespace {

using swelldem::InputError;
using namespace swelldem::fit;

// Two tests at w = 5 %, one at w = 10 %; forces exactly F = s·δ.
std::string good_csv() {
  return "test_id,w_percent,diameter_um,displacement_um,force_N\n"
         "a,5,700,0,0\n"
         "a,5,700,10,1\n"
         "a,5,700,20,2\n"
         "b,5,700,10,1.2\n"
         "b,5,700,20,2.4\n"
         "c,10,650,10,0.5\n"
         "c,10,650,20,1.0\n";
}

CompressionData parse(const std::string& text, CompressionOptions o = {}) {
  return parse_compression_csv(text, "t.csv", o);
}

// Parses `text`, expects an InputError whose message contains every needle.
void expect_refused(const std::string& text, const std::vector<std::string>& needles, CompressionOptions o = {}) {
  SCOPED_TRACE("input:\n" + text);
  swelldem::test::expect_refusal([&] { parse(text, o); }, needles);
}

TEST(Compression, ApparentStiffnessIsTheLeastSquaresSlopeThroughTheOrigin) {
  // Points (10 µm, 1 N), (20 µm, 2.1 N): k̃ = ΣFδ/Σδ² = (10·1 + 20·2.1)/(100 + 400) N/µm.
  const auto d = parse("test_id,x,diameter_um,displacement_um,force_N\n"
                       "a,0.05,700,0,0\na,0.05,700,10,1\na,0.05,700,20,2.1\na,0.05,700,40,9\n"
                       "b,0.10,700,10,1\nb,0.10,700,20,2\n");
  const double kt = (10e-6 * 1.0 + 20e-6 * 2.1) / (1e-10 + 4e-10);
  ASSERT_EQ(d.tests.size(), 2u);
  EXPECT_NEAR(d.tests[0].apparent_stiffness, kt, 1e-9 * kt);
  EXPECT_NEAR(d.tests[0].stiffness, kt / 700e-6, 1e-9 * kt / 700e-6);  // k = k̃/(2r)
  EXPECT_EQ(d.tests[0].n_window, 2u);  // 0 and 40 µm are outside 0 < δ ≤ 25 µm
  // centred R² of the line: 1 − SSres/SStot over the two window points
  const double r1 = 1.0 - kt * 10e-6, r2 = 2.1 - kt * 20e-6;
  const double mean = 1.55, sstot = (1 - mean) * (1 - mean) + (2.1 - mean) * (2.1 - mean);
  EXPECT_NEAR(d.tests[0].r2, 1.0 - (r1 * r1 + r2 * r2) / sstot, 1e-9);
  EXPECT_DOUBLE_EQ(d.tests[1].r2, 1.0);
}

TEST(Compression, GroupsByWaterContentWithMeanSdAndCount) {
  const auto d = parse(good_csv());
  ASSERT_EQ(d.groups.size(), 2u);
  EXPECT_DOUBLE_EQ(d.groups[0].x, 0.05);
  EXPECT_EQ(d.groups[0].count, 2u);
  const double ka = 1.0 / 10e-6 / 700e-6, kb = 1.2 / 10e-6 / 700e-6;
  EXPECT_NEAR(d.groups[0].mean, 0.5 * (ka + kb), 1e-9 * ka);
  EXPECT_NEAR(d.groups[0].sd, std::abs(ka - kb) / std::sqrt(2.0), 1e-9 * ka);
  EXPECT_NEAR(d.groups[0].se, d.groups[0].sd / std::sqrt(2.0), 1e-9 * ka);
  EXPECT_EQ(d.groups[1].count, 1u);
  EXPECT_NEAR(d.groups[1].mean, 0.5 / 10e-6 / 650e-6, 1e-6);
  EXPECT_EQ(d.units.water, "w_percent");
  EXPECT_EQ(d.water_column.line, 1);
  EXPECT_EQ(d.water_column.column, 2);
}

// Each case worked by hand. {10, 1, 4, 3, 2} (given unsorted): mean 20/5 = 4;
// squared deviations 36 + 9 + 0 + 1 + 4 = 50, sd = √(50/4) = √12.5, se = √12.5/√5
// = √2.5; sorted 1 2 3 4 10, median 3; |v − 3| = 7 2 1 0 1, median 1, MAD sd 1.4826.
// {1, 2, 4, 9}: mean 4; 9 + 4 + 0 + 25 = 38, sd = √(38/3), se = √(38/3)/2; median
// (2 + 4)/2 = 3; |v − 3| = 2 1 1 6, median (1 + 2)/2 = 1.5, MAD sd 1.4826 · 1.5.
// {2, 5}: mean 3.5; 2.25 + 2.25 = 4.5, sd √4.5, se √4.5/√2 = 1.5; median 3.5;
// |v − 3.5| = 1.5 1.5, MAD sd 1.4826 · 1.5. {7}: one value, sd, se and MAD sd 0.
TEST(Compression, GroupStatisticsMatchTheHandWorkedValues) {
  struct Case {
    std::vector<double> values;
    GroupStatistics expected;
  };
  const std::vector<Case> cases{
      {{10, 1, 4, 3, 2}, {4.0, std::sqrt(12.5), std::sqrt(2.5), 3.0, 1.4826}},
      {{1, 2, 4, 9}, {4.0, std::sqrt(38.0 / 3.0), std::sqrt(38.0 / 3.0) / 2.0, 3.0, 1.4826 * 1.5}},
      {{2, 5}, {3.5, std::sqrt(4.5), 1.5, 3.5, 1.4826 * 1.5}},
      {{7}, {7.0, 0.0, 0.0, 7.0, 0.0}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(::testing::PrintToString(c.values));
    const GroupStatistics s = group_statistics(c.values);
    EXPECT_DOUBLE_EQ(s.mean, c.expected.mean);
    EXPECT_DOUBLE_EQ(s.sd, c.expected.sd);
    EXPECT_DOUBLE_EQ(s.se, c.expected.se);
    EXPECT_DOUBLE_EQ(s.median, c.expected.median);
    EXPECT_DOUBLE_EQ(s.mad_sd, c.expected.mad_sd);
  }
}

TEST(Compression, AcceptsWhatLabSoftwareWrites) {
  // BOM, CRLF, quoted fields, columns in another order, an extra column, mm/mN/fraction units.
  const std::string text =
      "\xEF\xBB\xBF\"force_mN\",operator,\"displacement_mm\",x,test_id,diameter_mm\r\n"
      "1000,\"Smith, J\",0.01,0.05,\"a\",0.7\r\n"
      "2000,\"Smith, J\",0.02,0.05,\"a\",0.7\r\n"
      "1200,x,0.01,0.05,b,0.7\r\n"
      "2400,x,0.02,0.05,b,0.7\r\n"
      "500,x,0.01,0.1,c,0.65\r\n"
      "1000,x,0.02,0.1,c,0.65\r\n";
  const auto d = parse(text);
  const auto ref = parse(good_csv());
  ASSERT_EQ(d.tests.size(), ref.tests.size());
  for (std::size_t i = 0; i < d.tests.size(); ++i) {
    EXPECT_EQ(d.tests[i].id, ref.tests[i].id);
    EXPECT_NEAR(d.tests[i].stiffness, ref.tests[i].stiffness, 1e-12 * ref.tests[i].stiffness);
    EXPECT_NEAR(d.tests[i].x, ref.tests[i].x, 1e-15);
  }
  EXPECT_EQ(d.units.force, "force_mN");
  EXPECT_EQ(d.units.displacement, "displacement_mm");
}

TEST(Compression, DiameterFromTheCommandLineOrTheFileMean) {
  const std::string no_dia = "test_id,x,displacement_um,force_N\na,0.05,10,1\na,0.05,20,2\nb,0.1,10,1\nb,0.1,20,2\n";
  CompressionOptions o;
  o.diameter = 800e-6;
  const auto d = parse(no_dia, o);
  EXPECT_DOUBLE_EQ(d.tests[0].diameter, 800e-6);
  EXPECT_FALSE(d.tests[0].diameter_given);
  // empty cells for one test: the mean of the tests that give one
  const auto m = parse("test_id,x,diameter_um,displacement_um,force_N\n"
                       "a,0.05,600,10,1\na,0.05,600,20,2\nb,0.1,800,10,1\nb,0.1,800,20,2\nc,0.1,,10,1\nc,0.1,,20,2\n");
  EXPECT_NEAR(m.tests[2].diameter, 700e-6, 1e-15);
  expect_refused(no_dia, {"t.csv:2", "no diameter", "--diameter-um"});
}

TEST(Compression, WindowSelectsThePoints) {
  CompressionOptions o;
  o.window = 15e-6;
  expect_refused(good_csv(), {"t.csv:2:4", "1 point", "window"}, o);
}

// ---- every refusal names the line or the column ---------------------------

TEST(CompressionRefuses, EmptyFile) {
  expect_refused("", {"t.csv:1:", "empty", "expected a names row with a test id"});
  expect_refused("\n  \n", {"t.csv:1:", "empty"});
}

TEST(CompressionRefuses, HeaderOnly) {
  expect_refused("test_id,x,displacement_um,force_N\n", {"t.csv:2:", "not followed by any data row"});
}

TEST(CompressionRefuses, MissingRequiredColumn) {
  expect_refused("test_id,x,displacement_um\na,0.1,10\n", {"t.csv:1:", "no column for the force", "force_N", "N or mN"});
  expect_refused("x,displacement_um,force_N\n0.1,10,1\n", {"t.csv:1:", "test id", "test_id"});
  expect_refused("test_id,displacement_um,force_N\na,10,1\n", {"t.csv:1:", "water content", "w_percent"});
}

TEST(CompressionRefuses, ColumnWithUnknownUnit) {
  expect_refused("test_id,x,displacement_um,force_kN\na,0.1,10,1\n", {"t.csv:1:4", "'kN'", "N or mN"});
  expect_refused("test_id,x,displacement_in,force_N\na,0.1,10,1\n", {"t.csv:1:3", "'in'", "m, mm, um"});
  expect_refused("test_id,x,diameter,displacement_um,force_N\na,0.1,1,10,1\n", {"t.csv:1:3", "diameter", "no unit"});
}

TEST(CompressionRefuses, DuplicateHeaders) {
  expect_refused("test_id,x,displacement_um,force_N,x\na,0.1,10,1,0.1\n", {"t.csv:1:5", "duplicate"});
  // two spellings of one quantity
  expect_refused("test_id,x,w_percent,displacement_um,force_N\na,0.1,10,10,1\n", {"t.csv:1:3", "twice"});
}

TEST(CompressionRefuses, ShortAndLongRows) {
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,10,1\na,0.1,20\n", {"t.csv:3:4", "short"});
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,10,1,7\n", {"t.csv:2:5", "long"});
}

TEST(CompressionRefuses, NonNumericNanAndInf) {
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,10,1\na,0.1,20,two\n", {"t.csv:3:4", "not a number"});
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,10,nan\n", {"t.csv:2:4"});
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,inf,1\n", {"t.csv:2:3"});
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,10,\n", {"t.csv:2:4", "empty"});
}

TEST(CompressionRefuses, ValuesOutOfRange) {
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,10,1\na,0.1,20,-2\n", {"t.csv:3:4", "negative"});
  expect_refused("test_id,x,diameter_um,displacement_um,force_N\na,0.1,0,10,1\n", {"t.csv:2:3", "positive"});
  expect_refused("test_id,x,diameter_um,displacement_um,force_N\na,0.1,-700,10,1\n", {"t.csv:2:3", "positive"});
  expect_refused("test_id,w_percent,displacement_um,force_N\na,-4,10,1\n", {"t.csv:2:2", "negative"});
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,-3,1\n", {"t.csv:2:3", "negative"});
}

TEST(CompressionRefuses, TestWithFewerThanTwoPointsInTheWindow) {
  CompressionOptions o;
  o.diameter = 700e-6;
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,10,1\na,0.1,20,2\nb,0.2,0,0\nb,0.2,10,1\nb,0.2,30,3\n",
                 {"t.csv:4:3", "'b'", "1 point"}, o);
}

TEST(CompressionRefuses, InconsistentTests) {
  expect_refused("test_id,x,displacement_um,force_N\na,0.1,10,1\na,0.2,20,2\n", {"t.csv:3:2", "changes within"});
  expect_refused("test_id,x,diameter_um,displacement_um,force_N\na,0.1,700,10,1\na,0.1,710,20,2\n",
                 {"t.csv:3:3", "changes within"});
  expect_refused("test_id,x,diameter_um,displacement_um,force_N\na,0.1,700,10,1\na,0.1,,20,2\n",
                 {"t.csv:3:3", "some rows"});
  expect_refused("test_id,x,displacement_um,force_N\n,0.1,10,1\n", {"t.csv:2:1", "test_id"});
}

TEST(CompressionRefuses, MissingFileNamesIt) {
  try {
    read_compression_csv("/nonexistent/none.csv", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/none.csv"), std::string::npos);
  }
}

TEST(Compression, ReadsAFileAndHashesIt) {
  const std::filesystem::path dir = SWELLDEM_TEST_TMP;
  std::filesystem::create_directories(dir);
  const auto path = dir / "compression_read.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << good_csv();
  }
  const auto d = read_compression_csv(path.string(), {});
  EXPECT_EQ(d.file, path.string());
  EXPECT_EQ(d.sha256.size(), 64u);
  EXPECT_EQ(d.tests.size(), 3u);
}

// ---- lab files as they come ------------------------------------------------

const std::string kData = SWELLDEM_SOURCE_DIR "/data/compression/";

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

void expect_same_fit(const CompressionData& a, const CompressionData& b) {
  ASSERT_EQ(a.tests.size(), b.tests.size());
  for (std::size_t i = 0; i < a.tests.size(); ++i) {
    EXPECT_EQ(a.tests[i].id, b.tests[i].id);
    EXPECT_EQ(a.tests[i].x, b.tests[i].x);
    EXPECT_NEAR(a.tests[i].stiffness, b.tests[i].stiffness, 1e-12 * b.tests[i].stiffness) << a.tests[i].id;
  }
  const FitResult fa = fit_stiffness(a, {}), fb = fit_stiffness(b, {});
  for (Parameter k : kParameters) {
    const auto &pa = fa.parameters[k], &pb = fb.parameters[k];
    EXPECT_NEAR(pa.value, pb.value, 1e-9 * std::abs(pb.value)) << parameter_name(k);
    EXPECT_NEAR(pa.se, pb.se, 1e-9 * std::abs(pb.se)) << parameter_name(k);
  }
  EXPECT_EQ(a.units.water, b.units.water);
}

TEST(CompressionLab, ShippedManifestGivesTheSameFitAsTheLongFile) {
  // 50 files as a testing machine writes them: metadata lines, a names row, a
  // units row, Extension in mm, Load in N; a manifest with id, w and diameter.
  const auto manifest = read_compression_csv(kData + "lab_export/manifest.csv", {});
  const auto long_file = read_compression_csv(kData + "synthetic_couscous.csv", {});
  EXPECT_TRUE(manifest.manifest);
  EXPECT_EQ(manifest.tests[3].file, kData + "lab_export/w4.05_04.csv");
  EXPECT_EQ(manifest.tests[3].source_line, 5);
  EXPECT_EQ(manifest.tests[3].line.front(), 8);  // the first data row of its own file
  EXPECT_EQ(manifest.units.displacement, "displacement_mm");
  expect_same_fit(manifest, long_file);
}

// Each test of a manifest keeps the sha256 of its own file, as resolved against the manifest's
// folder (50 different files: 50 different hashes); a long file's tests keep none, the long file's
// own hash covering them.
TEST(CompressionLab, ManifestTestsKeepTheSha256OfTheirOwnFiles) {
  const auto manifest = read_compression_csv(kData + "lab_export/manifest.csv", {});
  ASSERT_EQ(manifest.tests.size(), 50u);
  std::set<std::string> distinct;
  for (const auto& t : manifest.tests) {
    EXPECT_EQ(t.file, kData + "lab_export/" + t.id + ".csv");
    EXPECT_EQ(t.sha256, swelldem::io::sha256_file(t.file)) << t.id;
    distinct.insert(t.sha256);
  }
  EXPECT_EQ(distinct.size(), 50u);
  EXPECT_EQ(distinct.count(manifest.sha256), 0u);
  for (const auto& t : read_compression_csv(kData + "synthetic_couscous.csv", {}).tests) EXPECT_EQ(t.sha256, "") << t.id;
}

TEST(CompressionLab, GermanSemicolonFileWithColumnMappingsGivesTheSameFit) {
  CompressionOptions o;
  for (const char* m : {"test_id=Probe", "w_percent=Wassergehalt", "diameter=Durchmesser", "displacement=Weg",
                        "force=Kraft"})
    o.input.columns.push_back(swelldem::io::parse_column_mapping(m));
  const auto de = read_compression_csv(kData + "synthetic_couscous_de.csv", o);
  EXPECT_EQ(de.units.diameter, "diameter_um");
  expect_same_fit(de, read_compression_csv(kData + "synthetic_couscous.csv", {}));
}

TEST(CompressionLab, ShippedSamplesAreWhatTheScriptMakesFromTheShippedData) {
  const auto dir = swelldem::test::scratch_dir("lab_samples");
  const auto r = swelldem::test::run_command("bash " SWELLDEM_SOURCE_DIR "/scripts/lab_samples.sh " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::size_t n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(e.path(), dir);
    EXPECT_EQ(read_bytes(e.path()), read_bytes(std::filesystem::path(SWELLDEM_SOURCE_DIR "/data") / rel)) << rel;
    ++n;
  }
  // manifest and 50 test files, twice (lab_export, machine_raw), the German long file, the German
  // measured curve, the logger file
  EXPECT_EQ(n, 105u);
}

TEST(CompressionLab, RawMachineRecordsGiveTheContactsTheScriptDrew) {
  const auto raw = read_compression_csv(kData + "machine_raw/manifest.csv", {});
  const auto clean = read_compression_csv(kData + "lab_export/manifest.csv", {});
  ASSERT_EQ(raw.tests.size(), clean.tests.size());
  std::size_t toe = 0;
  for (std::size_t i = 0; i < raw.tests.size(); ++i) {
    const auto& t = raw.tests[i];
    EXPECT_TRUE(t.contact.found) << t.id;
    // the shipped readings start where the readings in air end: 5-20 um, on the 1 um grid
    const double seating = t.raw_displacement[t.raw_displacement.size() - clean.tests[i].displacement.size()];
    // the shipped readings carry 10 mN of noise clipped at zero, ten times the air's: where that
    // noise puts the extended line's zero after the onset, the test is flagged for its toe and
    // its contact is the last reading in the noise, a reading before
    toe += t.contact.toe_flag ? 1 : 0;
    EXPECT_NEAR(t.contact.displacement, seating, t.contact.toe_flag ? 1e-6 + 1e-12 : 0.5e-6) << t.id;
  }
  EXPECT_LE(toe, 10u);
  const FitResult r = fit_stiffness(raw, FitOptions{}), c = fit_stiffness(clean, FitOptions{});
  for (Parameter p : {Parameter::k0, Parameter::gamma_k}) {  // inside the clean file's 95 % intervals
    EXPECT_GT(r.parameters[p].value, c.parameters[p].ci_low);
    EXPECT_LT(r.parameters[p].value, c.parameters[p].ci_high);
  }
}

TEST(CompressionLab, LongFileWithMetadataUnitsRowAndSynonyms) {
  const auto d = parse("Exported by;TestXpert\n"
                       "Sample;W (%);Particle diameter;Deflection;Load\n"
                       ";;[mm];(um);(mN)\n"
                       "a;5;0,7;10;1000\na;5;0,7;20;2000\nb;5;0,7;10;1200\nb;5;0,7;20;2400\n"
                       "c;10;0,65;10;500\nc;10;0,65;20;1000\n");
  const auto ref = parse(good_csv());
  ASSERT_EQ(d.tests.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(d.tests[i].stiffness, ref.tests[i].stiffness, 1e-12 * ref.tests[i].stiffness);
  EXPECT_EQ(d.units.force, "force_mN");
  EXPECT_EQ(d.water_column.line, 2);
}

TEST(CompressionLab, RefusesAManifestRowWhoseFileIsMissing) {
  const auto dir = swelldem::test::scratch_dir("manifest_missing");
  write_bytes(dir / "a.csv", "Extension (mm),Load (N)\n0.01,1\n0.02,2\n");
  write_bytes(dir / "m.csv", "test_id,x,diameter_um,file\na,0.1,700,a.csv\nb,0.2,700,sub/b.csv\n");
  try {
    read_compression_csv((dir / "m.csv").string(), {});
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir / "m.csv").string() + ":3:4 (column 'file')"), std::string::npos) << m;
    EXPECT_NE(m.find("'sub/b.csv'"), std::string::npos) << m;
    EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  }
}

TEST(CompressionLab, ManifestRefusalsNameTheTestsOwnFile) {
  const auto dir = swelldem::test::scratch_dir("manifest_refusals");
  write_bytes(dir / "a.csv", "Extension (mm),Load (N)\n0.01,1\n0.02,2\n");
  write_bytes(dir / "b.csv", "meta,1\nExtension (mm),Load (N)\n0.01,1\n0.02,-2\n");
  std::filesystem::create_directories(dir / "d.csv");
  const auto m = (dir / "m.csv").string();
  auto refused = [&](const std::string& manifest, const std::vector<std::string>& needles) {
    write_bytes(m, manifest);
    try {
      read_compression_csv(m, {});
      ADD_FAILURE() << manifest;
    } catch (const InputError& e) {
      for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
  };
  refused("test_id,x,file\na,0.1,a.csv\nb,0.2,b.csv\n", {(dir / "b.csv").string() + ":4:2", "negative"});
  refused("test_id,x,file\na,0.1,a.csv\na,0.2,a.csv\n", {m + ":3:1", "already listed at line 2"});
  refused("test_id,x,file\na,0.1,a.csv\nb,0.2,./a.csv\n", {m + ":3:3", "already listed at line 2"});
  refused("test_id,x,file\na,0.1,a.csv\nb,0.2,d.csv\n", {m + ":3:3", "directory"});
  refused("test_id,x,file\na,0.1,\n", {m + ":2:3", "empty file name"});
  refused("test_id,x,file\na,0.1,a.csv\n", {m + ":2", "has no diameter"});
}

TEST(CompressionLab, RefusesAnAmbiguousForceColumnNamingBoth) {
  expect_refused("test_id,x,diameter_um,displacement_um,Load (N),Force (mN)\na,0.1,700,10,1,1000\n",
                 {"t.csv:1:6", "two columns could be the force", "'Load (N)' (column 5)", "'Force (mN)' (column 6)"});
}

TEST(CompressionLab, RefusesMixedDecimalMarks) {
  expect_refused("test_id;x;diameter_um;displacement_um;force_N\na;0,1;700;10;1\na;0,1;700;20;2.5\n",
                 {"t.csv:3:5", "mixed decimal marks", "'2.5'", "line 2 column 2", "'0,1'"});
}

TEST(CompressionLab, RefusesAUnitsRowWithAnUnknownUnit) {
  expect_refused("test_id,x,diameter,displacement,force\n,,(um),(um),(kN)\na,0.1,700,10,1\n",
                 {"t.csv:2:5", "'kN'", "not known for the force", "N or mN"});
}

TEST(CompressionLab, ColumnMappingsAreChecked) {
  CompressionOptions o;
  o.input.columns = {swelldem::io::parse_column_mapping("weight=G")};
  expect_refused(good_csv(), {"unknown role 'weight'", "test_id, x, w_percent"}, o);
  o.input.columns = {swelldem::io::parse_column_mapping("force=Kraft")};
  expect_refused(good_csv(), {"t.csv:1:", "--column force=Kraft", "no column named 'Kraft'"}, o);
}

// ---- files that are never data ------------------------------------------------

TEST(CompressionRefuses, ForceZeroOverTheWholeWindowNamingFileLineAndColumn) {
  expect_refused("test_id,x,diameter_um,displacement_um,force_N\na,0.1,700,0,0\na,0.1,700,10,0\na,0.1,700,20,0\n"
                 "b,0.2,700,10,1\nb,0.2,700,20,2\n",
                 {"t.csv:3:5 (column 'force_N')", "test 'a'", "zero force at every point"});
}

TEST(CompressionRefuses, NulAndLatin1BytesWithLineAndColumn) {
  expect_refused(std::string("test_id,x,displacement_um,force_N\na,0.1,10,0.5") + '\0' + "156\n", {"t.csv:2:4", "NUL"});
  expect_refused("test_id,x,displacement_um,force_N\nw\xE9_1,0.1,10,1\nw\xE9_1,0.1,20,2\n",
                 {"t.csv:2:1", "0xE9", "not valid UTF-8"});
}

TEST(CompressionRefuses, ADirectoryOrADeviceAsTheFile) {
  for (const char* p : {SWELLDEM_SOURCE_DIR "/data", "/dev/null"}) {
    try {
      read_compression_csv(p, {});
      ADD_FAILURE() << p;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string(p) + ": cannot open the compression-test CSV: it is a", 0), 0u)
          << e.what();
    }
  }
}

}  // namespace
