// Tests of the `swelldem fit` and `swelldem synth-compression` commands, run as a user would.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "support/files.hpp"

#include "swelldem/fit/synthetic.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/plot.hpp"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

fs::path tmp(const std::string& name) {
  const fs::path d = fs::path(SWELLDEM_TEST_TMP) / "cmd_fit";
  fs::create_directories(d);
  return d / name;
}

// stderr goes to a file of this test's own: ctest runs the tests of this file in parallel processes.
CliRun run(const std::string& args) {
  const fs::path err = tmp(std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".stderr");
  const std::string cmd = std::string(SWELLDEM_CLI) + " " + args + " 2>" + err.string();
  CliRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int st = ::pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = swelldem::test::read_file(err);
  return r;
}

const std::string kData = std::string(SWELLDEM_SOURCE_DIR) + "/data/compression/synthetic_couscous.csv";
const std::string kWide = std::string(SWELLDEM_SOURCE_DIR) + "/data/compression/synthetic_wide_range.csv";
// The recipe of kWide, as data/README.md gives it.
const std::string kWideRecipe =
    "--w-percent 1,5,10,15,20,25,30,35,40,45 --beta-k 0.3 --gamma-k 15 --seed 20240612";

// Compression tests from a sigmoidal law (not eq. 2) with little scatter, as a CSV file.
std::string sigmoidal_csv() {
  swelldem::fit::SyntheticOptions s;
  s.x = {0.02, 0.06, 0.10, 0.14, 0.18, 0.22, 0.26, 0.30};
  s.cv_dry = s.cv_wet = 0.05;
  s.breaks = 0;
  s.seed = 31;
  s.stiffness = [](double x) { return 4.29e8 * (0.2 + 0.8 / (1.0 + std::exp((x - 0.15) / 0.02))); };
  const fs::path f = tmp("sigmoidal.csv");
  swelldem::io::write_file_atomic(
      f, swelldem::fit::compression_csv(swelldem::fit::synthesize_compression(s), swelldem::fit::CsvUnits::um_N_percent));
  return f.string();
}

TEST(CliFit, JsonHasTheDocumentedKeys) {
  const CliRun r = run("fit " + kData + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // Ceres/glog print nothing on a normal run
  const auto j = nlohmann::json::parse(r.out);
  for (const char* name : {"k0", "beta_k", "gamma_k"}) {
    const auto& p = j.at("parameters").at(name);
    EXPECT_TRUE(p.at("value").is_number()) << name;
    EXPECT_TRUE(p.contains("se")) << name;
    EXPECT_EQ(p.at("ci95").size(), 2u) << name;
    EXPECT_TRUE(p.at("fixed").is_boolean()) << name;
  }
  EXPECT_TRUE(j.at("parameters").at("beta_k").at("fixed").get<bool>());  // x <= 0.18: Table 1's 0.01
  EXPECT_DOUBLE_EQ(j.at("parameters").at("beta_k").at("value").get<double>(), 0.01);
  EXPECT_EQ(j["parameters"]["beta_k"].at("chosen_by"), "data");
  EXPECT_NE(j["parameters"]["beta_k"].at("why").get<std::string>().find("do not identify"), std::string::npos);
  const auto& lof = j.at("lack_of_fit");
  EXPECT_TRUE(lof.at("p_value").is_number());
  EXPECT_FALSE(lof.at("rejected").get<bool>());
  EXPECT_EQ(lof.at("level").get<double>(), 0.01);
  // today's answer on the shipped data: the same numbers as with beta_k fixed as asked
  const auto fixed = nlohmann::json::parse(run("fit " + kData + " --json --beta fixed").out);
  EXPECT_EQ(fixed["parameters"]["beta_k"]["chosen_by"], "options");
  for (const char* name : {"k0", "gamma_k"})
    for (const char* key : {"value", "se"}) EXPECT_EQ(j["parameters"][name][key], fixed["parameters"][name][key]);
  EXPECT_FALSE(j.at("parameters").at("gamma_k").at("fixed").get<bool>());
  for (const char* key : {"rmse", "r2", "n_tests", "n_groups", "flagged_tests", "converged"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.at("n_tests").get<int>(), 50);
  EXPECT_EQ(j.at("n_groups").get<int>(), 5);
  EXPECT_TRUE(j.at("converged").get<bool>());
  EXPECT_TRUE(j.at("flagged_tests").is_array());
  const double lo = j["parameters"]["gamma_k"]["ci95"][0], hi = j["parameters"]["gamma_k"]["ci95"][1];
  EXPECT_LT(lo, j["parameters"]["gamma_k"]["value"].get<double>());
  EXPECT_GT(hi, j["parameters"]["gamma_k"]["value"].get<double>());
}

TEST(CliFit, TableNamesTheParameters) {
  const CliRun r = run("fit " + kData + " --mode global --loss huber");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* s : {"k0", "beta_k", "fixed", "gamma_k", "95 % interval", "flagged tests", "converged"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(CliFit, OutWritesFitJsonResidualsAndPlot) {
  const fs::path out = tmp("out_ok");
  fs::remove_all(out);
  const bool plot = swelldem::report::gnuplot_available();
  const CliRun r = run("fit " + kData + " --json --out " + out.string() + (plot ? "" : " --no-plot"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(swelldem::test::read_file(out / "fit.json"));
  EXPECT_EQ(j.at("groups").size(), 5u);
  EXPECT_EQ(j.at("tests").size(), 50u);
  EXPECT_EQ(j.at("input").at("sha256").get<std::string>().size(), 64u);
  EXPECT_EQ(j.at("input").at("test_files"), nlohmann::json::array());  // a long file: its own hash covers every test
  EXPECT_TRUE(j.contains("solver"));
  const std::string csv = swelldem::test::read_file(out / "residuals.csv");
  EXPECT_EQ(csv.rfind("test_id,w_percent,displacement_um,force_N,in_window,", 0), 0u) << csv.substr(0, 100);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1551);  // header + every point
  if (plot) {
    EXPECT_GT(fs::file_size(out / "fit.png"), 1000u);
    for (const char* w : {"4.05", "7.89", "9.8", "11.55", "18.1"})  // every test's record, per water content
      EXPECT_TRUE(swelldem::test::is_whole_png(out / (std::string("curves_w") + w + ".png"))) << w;
    EXPECT_FALSE(fs::exists(out / "cycles.png"));  // no test is cyclic
  }
  // nothing else left behind (staging folders, scripts)
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".out_ok.partial"), std::string::npos) << e.path();
}

// The sha256 of every file in `dir`, by file name, as coreutils' sha256sum gives it: a route to
// the hash that shares no code with swelldem.
std::map<std::string, std::string> sha256sum_of(const fs::path& dir) {
  FILE* pipe = ::popen(("cd " + dir.string() + " && sha256sum *").c_str(), "r");
  std::map<std::string, std::string> sums;
  if (pipe == nullptr) return sums;
  char line[4096];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    const std::string l(line);
    const auto gap = l.find("  ");  // "<hash>  <name>\n"
    if (gap != std::string::npos) sums[l.substr(gap + 2, l.size() - gap - 3)] = l.substr(0, gap);
  }
  EXPECT_EQ(::pclose(pipe), 0);
  return sums;
}

// fit.json names every test file a manifest names, in the manifest's order and as resolved against
// its folder, with the sha256 of its bytes; one test file changed behind the unchanged manifest
// (a blank line appended: the same numbers, other bytes) changes that file's entry and no other.
TEST(CliFit, FitJsonNamesEveryTestFileOfAManifestWithItsSha256) {
  const fs::path dir = tmp("manifest_sha256");
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(std::string(SWELLDEM_SOURCE_DIR) + "/data/compression/lab_export", dir / "lab");
  auto fit_json = [&](const std::string& out) {
    const CliRun r = run("fit --no-plot " + (dir / "lab" / "manifest.csv").string() + " --out " + (dir / out).string());
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? nlohmann::json::parse(swelldem::test::read_file(dir / out / "fit.json")) : nlohmann::json{};
  };
  const auto before = fit_json("a");
  const auto sums = sha256sum_of(dir / "lab");
  ASSERT_EQ(sums.size(), 51u);  // the manifest and its 50 test files
  const auto& files = before["input"]["test_files"];
  ASSERT_EQ(files.size(), 50u);
  EXPECT_EQ(before["input"]["sha256"], sums.at("manifest.csv"));
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string id = before["tests"][i]["id"];  // the manifest's order
    EXPECT_EQ(files[i]["test_id"], id);
    EXPECT_EQ(files[i]["file"], (dir / "lab" / (id + ".csv")).string());
    EXPECT_EQ(files[i]["sha256"], sums.at(id + ".csv")) << id;
  }
  std::ofstream(dir / "lab" / "w9.8_03.csv", std::ios::app) << "\n";
  const auto after = fit_json("b");
  const std::string changed = sha256sum_of(dir / "lab").at("w9.8_03.csv");
  EXPECT_NE(changed, sums.at("w9.8_03.csv"));
  EXPECT_EQ(after["input"]["sha256"], before["input"]["sha256"]);
  ASSERT_EQ(after["input"]["test_files"].size(), 50u);
  for (std::size_t i = 0; i < 50; ++i) {
    auto expected = files[i];
    if (expected["test_id"] == "w9.8_03") expected["sha256"] = changed;
    EXPECT_EQ(after["input"]["test_files"][i], expected) << i;
  }
  EXPECT_EQ(after["parameters"], before["parameters"]);  // the same numbers were read
}

TEST(CliFit, BadFileFailsWithLineAndColumnAndWritesNothing) {
  const fs::path bad = tmp("bad.csv");
  {
    std::ofstream f(bad);
    f << "test_id,w_percent,diameter_um,displacement_um,force_N\n"
         "a,5,700,10,1\n"
         "a,5,700,20,oops\n";
  }
  const fs::path out = tmp("out_bad");
  fs::remove_all(out);
  const CliRun r = run("fit " + bad.string() + " --out " + out.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find(bad.string() + ":3:5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("force_N"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliFit, UnidentifiableFitFailsWithAdviceAndWritesNothing) {
  const fs::path out = tmp("out_unid");
  fs::remove_all(out);
  const CliRun r = run("fit " + kData + " --free beta_k --out " + out.string());
  EXPECT_EQ(r.status, 3);  // NumericalError
  EXPECT_NE(r.err.find("--fix beta_k=0.01"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // a rank-deficient problem (gamma_k has no effect once beta_k = 1) is explained, and glog stays silent
  const CliRun d = run("fit " + kData + " --fix beta_k=1");
  EXPECT_EQ(d.status, 3);
  EXPECT_NE(d.err.find("gamma_k"), std::string::npos) << d.err;
  EXPECT_EQ(d.err.find("WARNING"), std::string::npos) << d.err;
  EXPECT_EQ(std::count(d.err.begin(), d.err.end(), '\n'), 1) << d.err;
}

TEST(CliFit, WideRangeDataFreeBetaAndHoldTheTruth) {
  const CliRun r = run("fit " + kWide + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["parameters"]["beta_k"]["fixed"].get<bool>());
  EXPECT_EQ(j["parameters"]["beta_k"]["chosen_by"], "data");
  const std::pair<const char*, double> truth[] = {{"k0", 4.29e8}, {"beta_k", 0.3}, {"gamma_k", 15.0}};
  for (const auto& [name, value] : truth) {
    const auto& ci = j["parameters"][name]["ci95"];
    EXPECT_LE(ci[0].get<double>(), value) << name;
    EXPECT_GE(ci[1].get<double>(), value) << name;
  }
  EXPECT_FALSE(j["lack_of_fit"]["rejected"].get<bool>());
}

TEST(CliFit, LackOfFitExitsThreeAfterWritingItsOutputs) {
  const std::string data = sigmoidal_csv();
  const fs::path out = tmp("out_lof");
  fs::remove_all(out);
  const CliRun r = run("fit " + data + " --no-plot --json --out " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("eq. 2 does not describe these data"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--accept-lack-of-fit"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // the results are still printed ...
  EXPECT_TRUE(j["lack_of_fit"]["rejected"].get<bool>());
  EXPECT_LT(j["lack_of_fit"]["p_value"].get<double>(), 0.01);
  const auto saved = nlohmann::json::parse(swelldem::test::read_file(out / "fit.json"));  // ... and written
  EXPECT_TRUE(saved["lack_of_fit"]["rejected"].get<bool>());
  // the text says so first, and where
  const CliRun t = run("fit " + data);
  EXPECT_EQ(t.status, 3);
  EXPECT_NE(t.out.find("LACK OF FIT: eq. 2 does not describe these data"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("furthest from the fitted curve are at w = "), std::string::npos) << t.out;
  // accepted: exit 0, the rejection still reported
  const CliRun a = run("fit " + data + " --json --accept-lack-of-fit");
  EXPECT_EQ(a.status, 0) << a.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_TRUE(ja["lack_of_fit"]["rejected"].get<bool>());
  EXPECT_TRUE(ja["lack_of_fit"]["accepted"].get<bool>());
}

TEST(CliFit, BetaOptions) {
  auto beta = [](const std::string& args) {
    const CliRun r = run("fit " + kWide + " --json --accept-lack-of-fit " + args);  // beta_k fixed misfits these data
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
    return nlohmann::json::parse(r.out)["parameters"]["beta_k"];
  };
  EXPECT_FALSE(beta("")["fixed"].get<bool>());  // auto: identified and needed
  EXPECT_TRUE(beta("--beta fixed")["fixed"].get<bool>());
  EXPECT_EQ(beta("--fix beta_k=0.2")["value"].get<double>(), 0.2);  // --fix alone fixes
  EXPECT_EQ(beta("--fix beta_k=0.2")["chosen_by"], "options");
  EXPECT_EQ(beta("--fix beta_k=0.2 --beta auto")["chosen_by"], "data");  // 0.2 is then the fallback
  EXPECT_FALSE(beta("--free beta_k")["fixed"].get<bool>());
  EXPECT_EQ(beta("--free beta_k")["chosen_by"], "options");
  for (const char* bad : {"--beta fixed --free beta_k", "--fix beta_k=0.2 --free beta_k", "--beta free --fix beta_k=0.2",
                          "--beta auto --free beta_k", "--beta maybe"}) {
    const CliRun r = run("fit " + kWide + " " + bad);
    EXPECT_NE(r.status, 0) << bad;
    EXPECT_NE(r.status, 3) << bad;
    EXPECT_EQ(r.out, "") << bad;
  }
}

TEST(CmdSynthCompression, RegeneratesTheWideRangeData) {
  const fs::path f = tmp("synth_wide.csv");
  const CliRun r = run("synth-compression " + kWideRecipe + " --out " + f.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(swelldem::test::read_file(f), swelldem::test::read_file(kWide));
}

TEST(CmdSynthCompression, RegeneratesTheShippedData) {
  const fs::path f = tmp("synth.csv");
  const CliRun r = run("synth-compression --out " + f.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(swelldem::test::read_file(f), swelldem::test::read_file(kData));
  const fs::path g = tmp("synth_mm.csv");
  ASSERT_EQ(run("synth-compression --units mm-mN-fraction --out " + g.string()).status, 0);
  // the same data in other units give the same fit
  const CliRun a = run("fit " + kData + " --json"), b = run("fit " + g.string() + " --json");
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  for (const char* name : {"k0", "gamma_k"}) {
    const double va = ja["parameters"][name]["value"], vb = jb["parameters"][name]["value"];
    EXPECT_NEAR(va, vb, 1e-9 * std::abs(va)) << name;
  }
}

}  // namespace

// The brittle warning names every brittle test, where it broke and by which rule: the three breaks
// of the shipped file by their force drop; with a stricter --min-r2, tests by their window R2.
TEST(CliFit, TheBrittleWarningSaysWhichTestsBrokeWhereAndByWhichRule) {
  const CliRun r = run("fit " + kData);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto line_of = [](const std::string& text, const std::string& start) {
    const auto a = text.find(start);
    return a == std::string::npos ? std::string() : text.substr(a, text.find('\n', a) - a);
  };
  const std::string warning = line_of(r.out, "  warning: 3 brittle tests are in the group means: ");
  ASSERT_FALSE(warning.empty()) << r.out;
  for (const auto& id : swelldem::fit::synthetic_broken_ids(swelldem::fit::SyntheticOptions{})) {
    const auto at = warning.find(id + " at ");
    ASSERT_NE(at, std::string::npos) << id << " not in: " << warning;
    EXPECT_EQ(warning.compare(warning.find(" um from contact (", at), 18, " um from contact ("), 0) << warning;
  }
  EXPECT_EQ(std::count(warning.begin(), warning.end(), '('), 4) << warning;  // 3 drops + the advice's
  const CliRun strict = run("fit " + kData + " --min-r2 0.99999 --accept-lack-of-fit");
  const std::string by_r2 = line_of(strict.out, "  warning: ");
  EXPECT_NE(by_r2.find("(window R2 0.99"), std::string::npos) << by_r2;
  EXPECT_NE(by_r2.find(" < 0.99999)"), std::string::npos) << by_r2;
}
