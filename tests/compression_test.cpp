// Tests of fit/compression.hpp: the compression-test reader, apparent stiffness and groups.
#include "swelldem/fit/compression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "swelldem/error.hpp"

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
  try {
    parse(text, o);
    FAIL() << "accepted:\n" << text;
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const auto& n : needles) EXPECT_NE(m.find(n), std::string::npos) << "message: " << m << "\nmissing: " << n;
  }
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
  expect_refused("", {"t.csv:1:1", "empty"});
  expect_refused("\n  \n", {"t.csv:1:1", "empty"});
}

TEST(CompressionRefuses, HeaderOnly) { expect_refused("test_id,x,displacement_um,force_N\n", {"t.csv:2:1", "no data"}); }

TEST(CompressionRefuses, MissingRequiredColumn) {
  expect_refused("test_id,x,displacement_um\na,0.1,10\n", {"t.csv:1", "force", "force_N or force_mN"});
  expect_refused("x,displacement_um,force_N\n0.1,10,1\n", {"t.csv:1", "test_id"});
  expect_refused("test_id,displacement_um,force_N\na,10,1\n", {"t.csv:1", "x or w_percent"});
}

TEST(CompressionRefuses, ColumnWithUnknownUnit) {
  expect_refused("test_id,x,displacement_um,force_kN\na,0.1,10,1\n",
                 {"t.csv:1:4", "force_kN", "force_N or force_mN"});
  expect_refused("test_id,x,displacement_in,force_N\na,0.1,10,1\n",
                 {"t.csv:1:3", "displacement_um, displacement_mm or displacement_m"});
  expect_refused("test_id,x,diameter,displacement_um,force_N\na,0.1,1,10,1\n", {"t.csv:1:3", "diameter_um"});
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

}  // namespace
