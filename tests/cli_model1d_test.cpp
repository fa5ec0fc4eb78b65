// Runs the built `swelldem` program: model1d --json keys, regime-map files,
// and a refused input giving a non-zero exit and a clear message.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {

using swelldem::test::run_cli;
using swelldem::test::scratch_dir;

TEST(CliModel1d, JsonHasTheDocumentedKeys) {
  const auto r = run_cli("model1d --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"p_hat", "regime", "peak_x", "peak_eps", "final_eps"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["regime"], "dilation-compaction");  // defaults: p = p_hat / 10
  EXPECT_NEAR(j["p_hat"].get<double>(), 1.0 / 71.28, 1e-15);
}

TEST(CliModel1d, WritesCurveWithDocumentedColumns) {
  const auto dir = scratch_dir("cli_model1d");
  const auto csv = dir / "curve.csv";
  const auto r = run_cli("model1d --points 11 --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x,eps_n,eps_swelling,eps_softening,deps_dx");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 11);
}

TEST(CliModel1d, RefusesK0NotAboveTwoP) {
  const auto r = run_cli("model1d --K0 1 --p 0.6");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("K0 > 2p"), std::string::npos) << r.out;
}

TEST(CliModel1d, HelpDocumentsDefaults) {
  const auto r = run_cli("model1d --help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--K0", "--beta", "--gamma", "--alpha-r", "--p", "--x-max", "--json", "--out", "--plot"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  EXPECT_NE(r.out.find("p_hat/10"), std::string::npos);
}

TEST(CliRegimeMap, WritesCsvAndCounts) {
  const auto dir = scratch_dir("cli_regime_map");
  const auto r = run_cli("regime-map --np 4 --ngamma 3 --plot '' --json --out " + (dir / "map.csv").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cells"], 12);
  EXPECT_TRUE(std::filesystem::exists(dir / "map.csv"));
}

}  // namespace
