// Tests for apps/input_cli.hpp through the built program: --column,
// --header-row, --delimiter and --decimal reach the readers of fit, compare
// and calibrate, and the shipped lab-style samples give the same results as
// the shipped files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>
#include <filesystem>
#include <fstream>
#include <iterator>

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

// A reading option's value is checked by its option, before any file is read: exit 2 (a value
// refused by its check, as for every option), the option named, the file not.
TEST(InputCli, OptionValuesAreRefusedBeforeAnyFileIsRead) {
  const std::vector<std::pair<std::string, std::string>> bad{
      {"--column weight=G", "--column: unknown role 'weight'; the roles are test_id, x, w_percent"},
      {"--column force", "--column: 'force': expected ROLE=HEADER or ROLE=HEADER:unit"},
      {"--delimiter :", "--delimiter: expected ',', ';' or tab"},
      {"--decimal ';'", "--decimal: expected '.' or ','"},
      {"--header-row 0", "--header-row: Value 0 not in range 1 to"}};
  for (const auto& [args, message] : bad) {
    const auto r = run_cli("fit " + args + " " + kData + "compression/synthetic_couscous.csv");
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(r.out.find("synthetic_couscous.csv"), std::string::npos) << args << "\n" << r.out;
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
                         (dir / "zeit.csv").string() + " --predicted " + (dir / "curve.csv").string() + " --tau-h 5.5" +
                         " --out " + (dir / "c").string());
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST(InputCli, ADirectoryAsTheFileIsAnInputError) {
  const auto r = run_cli("fit " + kData + "compression");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("'" + kData + "compression': it is a directory, not a file"), std::string::npos) << r.out;
}

// A manifest's test files are inputs: an --out that holds one is refused and the file kept, even
// when the folder is an earlier run's results (which a run replaces whole). Here a test file was put
// in place of the earlier run's residuals.csv.
TEST(InputCli, AnOutputFolderHoldingAManifestsTestFileIsRefused) {
  const auto dir = scratch_dir("input_cli_manifest_out");
  const auto res = dir / "res";
  ASSERT_EQ(run_cli("fit --no-plot " + kData + "compression/synthetic_couscous.csv --out " + res.string()).status, 0);
  std::filesystem::copy_file(kData + "compression/lab_export/w4.05_01.csv", res / "residuals.csv",
                             std::filesystem::copy_options::overwrite_existing);
  std::string manifest;
  std::ifstream in(kData + "compression/lab_export/manifest.csv");
  for (std::string line; std::getline(in, line);) {
    const std::string file = line.substr(line.rfind(',') + 1);
    if (file == "file") manifest += line + "\n";
    else if (file == "w4.05_01.csv") manifest += line.substr(0, line.rfind(',') + 1) + "res/residuals.csv\n";
    else manifest += line.substr(0, line.rfind(',') + 1) + kData + "compression/lab_export/" + file + "\n";
  }
  std::ofstream(dir / "manifest.csv") << manifest;
  auto bytes = [](const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  const std::string before = bytes(res / "residuals.csv");
  const auto r = run_cli("fit --no-plot " + (dir / "manifest.csv").string() + " --out " + res.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("holds the input '" + (res / "residuals.csv").string() + "'"), std::string::npos) << r.out;
  EXPECT_EQ(bytes(res / "residuals.csv"), before);
  const auto ok = run_cli("fit --no-plot " + (dir / "manifest.csv").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(ok.status, 0) << ok.out;
}

}  // namespace
}  // namespace swelldem::test
