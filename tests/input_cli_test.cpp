// Tests for apps/input_cli.hpp through the built program: --column,
// --header-row, --delimiter and --decimal reach the readers of fit, compare
// and calibrate, and the shipped lab-style samples give the same results as
// the shipped files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

#include "support/cli.hpp"

namespace swelldem::test {
namespace {

const std::string kData = SWELLDEM_SOURCE_DIR "/data/";
const std::string kGerman =
    "--column test_id=Probe --column w_percent=Wassergehalt --column diameter=Durchmesser "
    "--column displacement=Weg --column force=Kraft";

nlohmann::json fit_json(const std::string& args) {
  const CliResult r = run_cli("fit --json " + args);
  EXPECT_EQ(r.status, 0) << r.out;
  return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
}

void expect_same_parameters(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_TRUE(a.contains("parameters") && b.contains("parameters"));
  for (const char* p : {"k0", "gamma_k"})
    for (const char* k : {"value", "se"}) {
      const double x = a["parameters"][p][k], y = b["parameters"][p][k];
      EXPECT_NEAR(x, y, 1e-9 * std::abs(y)) << p << " " << k;
    }
}

TEST(InputCli, ManifestAndMappedGermanFileFitLikeTheLongFile) {
  const auto ref = fit_json(kData + "compression/synthetic_couscous.csv");
  expect_same_parameters(fit_json(kData + "compression/lab_export/manifest.csv"), ref);
  // The options before and after the file.
  expect_same_parameters(fit_json(kGerman + " " + kData + "compression/synthetic_couscous_de.csv"), ref);
  expect_same_parameters(fit_json(kData + "compression/synthetic_couscous_de.csv " + kGerman + " --decimal ,"), ref);
}

TEST(InputCli, OverridesReachTheReader) {
  const std::string de = kData + "compression/synthetic_couscous_de.csv";
  const auto point = run_cli("fit " + de + " " + kGerman + " --decimal .");
  EXPECT_EQ(point.status, 2) << point.out;
  EXPECT_NE(point.out.find(de + ":3:2 (column 'Wassergehalt [%]'): '4,05' uses a decimal comma"), std::string::npos)
      << point.out;
  const auto comma = run_cli("fit " + kData + "compression/synthetic_couscous.csv --delimiter ';'");
  EXPECT_EQ(comma.status, 2) << comma.out;
  EXPECT_NE(comma.out.find("separated by ';', but this line seems to use ','"), std::string::npos) << comma.out;
  // --header-row 1 names the metadata line (2 cells) as the names row.
  const auto row = run_cli("fit " + de + " " + kGerman + " --header-row 1");
  EXPECT_EQ(row.status, 2) << row.out;
  EXPECT_NE(row.out.find(de + ":2:3: row has 5 cells but the header has 2 columns"), std::string::npos) << row.out;
}

TEST(InputCli, UsageErrorsAreFoundBeforeAnyFileIsRead) {
  for (const char* bad : {"--column weight=G", "--column force", "--delimiter :", "--decimal ;", "--header-row 0"}) {
    const auto r = run_cli(std::string("fit ") + bad + " " + kData + "compression/synthetic_couscous.csv");
    EXPECT_NE(r.status, 0) << bad;
    EXPECT_NE(r.status, 2) << bad << ": a usage error, not an input error\n" << r.out;
  }
  const auto role = run_cli("compare --measured-column time=Zeit --measured m.csv --predicted p.csv");
  EXPECT_NE(role.status, 0);  // --measured-column belongs to calibrate only
}

TEST(InputCli, CompareReadsTheSemicolonSampleLikeTheShippedCurve) {
  const auto dir = scratch_dir("input_cli_compare");
  {
    std::ofstream p(dir / "curve.csv");
    p << "x,dh_h0\n";
    for (int i = 0; i <= 100; ++i) p << 0.00495 * i << "," << 0.2 * 0.00495 * i << "\n";
  }
  auto run = [&](const std::string& measured, const std::string& out) {
    const auto r = run_cli("compare --json --no-plot --measured " + measured + " --predicted " +
                           (dir / "curve.csv").string() + " --out " + (dir / out).string());
    EXPECT_EQ(r.status, 0) << r.out;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
  };
  const auto a = run(kData + "oedometer/measured_F0.5N.csv", "a");
  const auto b = run(kData + "oedometer/measured_F0.5N_de.csv", "b");
  for (const char* k : {"rmse", "bias", "tau", "n_points"}) EXPECT_EQ(a[k], b[k]) << k;
  // The same through a mapping of the lab's own names.
  std::ofstream(dir / "zeit.csv") << "Zeit (h);Hoehe [%]\n0,5;1,3\n1;3,2\n2;5,2\n";
  const auto r = run_cli("compare --no-plot --column time=Zeit --column dh_h0=Hoehe --measured " +
                         (dir / "zeit.csv").string() + " --predicted " + (dir / "curve.csv").string() + " --tau 20000" +
                         " --out " + (dir / "c").string());
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST(InputCli, ADirectoryAsTheFileIsAnInputError) {
  const auto r = run_cli("fit " + kData + "compression");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(kData + "compression: cannot open the compression-test CSV: it is a directory"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace swelldem::test
