// An installed swelldem (cmake --install into a fresh prefix) runs the main job on the data it
// installed beside itself, with no path into the source or build tree, and reports its version.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/files.hpp"

namespace swelldem {
namespace {

namespace fs = std::filesystem;

TEST(CliInstall, InstalledProgramRunsTheMainJobOnItsOwnData) {
  const fs::path dir = test::scratch_dir("cli_install");
  const fs::path prefix = dir / "prefix";
  const auto installed = test::run_command("cmake --install " SWELLDEM_BUILD_DIR " --prefix " + prefix.string());
  ASSERT_EQ(installed.status, 0) << installed.out;
  const fs::path bin = prefix / "bin" / "swelldem";
  ASSERT_TRUE(fs::exists(bin));
  for (const char* f : {"data/compression/synthetic_couscous.csv", "data/oedometer/measured_F0.5N.csv",
                        "data/scenes/oedometer.toml", "docs/model.md", "README.md"})
    EXPECT_TRUE(fs::exists(prefix / "share" / "swelldem" / f)) << f;

  const auto version = test::run_command(bin.string() + " --version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out, "swelldem 0.3.0\n");

  // The main job with its default inputs (a small scene, so the test stays fast), run from the prefix.
  const auto run = test::run_command("cd " + dir.string() + " && " + bin.string() +
                                     " calibrate --quiet --no-plot --json --members 2 --threads 2 --force 0.2 "
                                     "--tau-h 5 --set n_particles=24 --set width=4e-3 --out out");
  ASSERT_EQ(run.status, 0) << run.out;
  const auto j = nlohmann::json::parse(test::read_file(dir / "out" / "calibrate.json"));
  const std::string share = (prefix / "share" / "swelldem" / "data").string();
  for (const char* input : {"compression", "measured"}) {
    const std::string file = j.at("inputs").at(input).at("file").get<std::string>();
    EXPECT_EQ(file.rfind(share, 0), 0u) << input << ": " << file;
  }
}

}  // namespace
}  // namespace swelldem
