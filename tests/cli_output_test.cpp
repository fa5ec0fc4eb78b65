// Output folders through the `swelldem` program (io/output.hpp, io/interrupt.hpp as the commands use
// them): an input is never replaced, a rerun leaves exactly its own files, an interrupted run leaves
// nothing, a killed run's leftovers go with the next run, two runs into one folder: one wins whole,
// the other fails; `--out .` works.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "support/cli.hpp"
#include "swelldem/report/plot.hpp"

namespace {
namespace fs = std::filesystem;
using swelldem::test::run_cli;
using swelldem::test::scratch_dir;

const std::string kSmall = " --set n_particles=30 --set steps=2000 --set curve_points=4 --quiet ";
const std::string kScene = std::string(SWELLDEM_SOURCE_DIR) + "/data/scenes/oedometer.toml";
const std::string kCompression = std::string(SWELLDEM_SOURCE_DIR) + "/data/compression/synthetic_couscous.csv";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::set<std::string> tree(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.insert(e.path().lexically_relative(dir).string());
  return names;
}

std::set<std::string> top(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// Waits (up to 20 s) until `dir` holds an entry whose name starts with `prefix`.
bool appears(const fs::path& dir, const std::string& prefix) {
  for (int i = 0; i < 2000; ++i) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// A run long enough to be interrupted (killed long before its end), writing VTK snapshots all along.
std::vector<std::string> long_run(const fs::path& out) {
  return {"simulate", "--set", "n_particles=30", "--set", "steps=200000000", "--set", "curve_points=4", "--quiet",
          "--no-plot", "--vtk-every", "200", "--out", out.string()};
}

TEST(CliOutput, AnInputIsNeverReplaced) {
  const auto dir = scratch_dir("cli_output_inputs");
  fs::create_directories(dir / "Z");
  fs::copy_file(kScene, dir / "Z" / "scene.toml");
  const std::string scene = read(dir / "Z" / "scene.toml");
  auto r = run_cli("simulate" + kSmall + "--set mu=0.1 --config " + (dir / "Z" / "scene.toml").string() + " --out " +
                   (dir / "Z").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("holds the input"), std::string::npos) << r.out;
  EXPECT_EQ(read(dir / "Z" / "scene.toml"), scene);
  EXPECT_EQ(top(dir / "Z"), (std::set<std::string>{"scene.toml"}));
  EXPECT_EQ(top(dir), (std::set<std::string>{"Z"}));  // no temporary folder or lock left beside it
  // fit: the data's own folder.
  fs::create_directories(dir / "F");
  fs::copy_file(kCompression, dir / "F" / "residuals.csv");
  const std::string data = read(dir / "F" / "residuals.csv");
  r = run_cli("fit " + (dir / "F" / "residuals.csv").string() + " --out " + (dir / "F").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(read(dir / "F" / "residuals.csv"), data);
  // A single output file that is the input.
  r = run_cli("synth-oedometer --config " + (dir / "Z" / "scene.toml").string() + " --out " +
              (dir / "Z" / "scene.toml").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("is the input"), std::string::npos) << r.out;
  EXPECT_EQ(read(dir / "Z" / "scene.toml"), scene);
}

TEST(CliOutput, ARerunHoldsExactlyItsOwnFiles) {
  const auto dir = scratch_dir("cli_output_rerun");
  const auto out = (dir / "run").string();
  // A guard stop: INCOMPLETE, curve.png, VTK snapshots.
  auto r = run_cli("simulate" + kSmall + "--set beta_k=1e-4 --force 5 --vtk-every 1000 --out " + out);
  ASSERT_EQ(r.status, 3) << r.out;
  ASSERT_TRUE(fs::exists(dir / "run" / "INCOMPLETE"));
  ASSERT_TRUE(fs::exists(dir / "run" / "vtk"));
  r = run_cli("simulate" + kSmall + "--no-plot --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(tree(dir / "run"),
            (std::set<std::string>{".swelldem-files", "curve.csv", "scene.toml", "summary.json"}));
  EXPECT_NE(read(dir / "run" / "summary.json").find("\"complete\": true"), std::string::npos);
  // A folder with a file of the user's is refused, and kept as it is.
  std::ofstream(dir / "run" / "notes.txt") << "mine";
  r = run_cli("simulate" + kSmall + "--no-plot --out " + out);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("'notes.txt'"), std::string::npos) << r.out;
  EXPECT_EQ(read(dir / "run" / "notes.txt"), "mine");
}

TEST(CliOutput, OutDotWorks) {
  const auto dir = scratch_dir("cli_output_dot");
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  const auto first = run_cli("simulate" + kSmall + "--no-plot --out .");
  const auto again = run_cli("simulate" + kSmall + "--no-plot --out .");
  std::ofstream("notes.txt") << "mine";
  const auto refused = run_cli("simulate" + kSmall + "--no-plot --out .");
  fs::current_path(before);
  EXPECT_EQ(first.status, 0) << first.out;
  EXPECT_EQ(again.status, 0) << again.out;
  EXPECT_EQ(refused.status, 2) << refused.out;
  EXPECT_EQ(tree(dir), (std::set<std::string>{".swelldem-files", "curve.csv", "notes.txt", "scene.toml", "summary.json"}));
}

TEST(CliOutput, AnInterruptedRunLeavesNothing) {
  for (int sig : {SIGINT, SIGTERM}) {
    const auto dir = scratch_dir("cli_output_interrupt");
    const pid_t pid = swelldem::test::spawn_cli(long_run(dir / "run"), dir.parent_path() / "cli_output_interrupt.log");
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(appears(dir, ".run.swelldem-partial-")) << read(dir.parent_path() / "cli_output_interrupt.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // inside the DEM, snapshots being written
    ::kill(pid, sig);
    const auto end = swelldem::test::wait_cli(pid);
    EXPECT_EQ(end.signal, sig) << "exit " << end.code;  // ended by the signal, after the cleanup
    EXPECT_TRUE(top(dir).empty()) << "left: " << *top(dir).begin();
  }
}

TEST(CliOutput, AKilledRunsLeftoversGoWithTheNextRun) {
  const auto dir = scratch_dir("cli_output_killed");
  const pid_t pid = swelldem::test::spawn_cli(long_run(dir / "run"), dir.parent_path() / "cli_output_killed.log");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(appears(dir, ".run.swelldem-partial-"));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(swelldem::test::wait_cli(pid).signal, SIGKILL);
  const auto left = top(dir);
  ASSERT_EQ(left.size(), 2u);  // the temporary folder and the lock file, clearly named
  EXPECT_EQ(*left.begin(), ".run.swelldem-lock");
  EXPECT_EQ(left.rbegin()->rfind(".run.swelldem-partial-", 0), 0u) << *left.rbegin();
  const auto r = run_cli("simulate" + kSmall + "--no-plot --out " + (dir / "run").string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(top(dir), (std::set<std::string>{"run"}));
}

TEST(CliOutput, TwoRunsIntoOneFolderOneWinsWhole) {
  const auto dir = scratch_dir("cli_output_concurrent");
  // The first run lasts about half a second (its swelling alone: 400 000 steps); the second starts while it runs.
  const pid_t first = swelldem::test::spawn_cli(
      {"simulate", "--set", "n_particles=30", "--set", "steps=400000", "--set", "curve_points=4", "--quiet",
       "--no-plot", "--out", (dir / "run").string()},
      dir.parent_path() / "cli_output_concurrent.log");
  ASSERT_GT(first, 0);
  ASSERT_TRUE(appears(dir, ".run.swelldem-partial-"));
  const auto second = run_cli("simulate" + kSmall + "--no-plot --out " + (dir / "run").string());
  const auto end = swelldem::test::wait_cli(first);
  EXPECT_EQ(second.status, 2) << second.out;
  EXPECT_NE(second.out.find("another swelldem run (pid " + std::to_string(first) + ")"), std::string::npos)
      << second.out;
  EXPECT_EQ(end.code, 0) << read(dir.parent_path() / "cli_output_concurrent.log");
  EXPECT_EQ(top(dir), (std::set<std::string>{"run"}));
  EXPECT_EQ(tree(dir / "run"), (std::set<std::string>{".swelldem-files", "curve.csv", "scene.toml", "summary.json"}));
  EXPECT_NE(read(dir / "run" / "scene.toml").find("steps = 400000"), std::string::npos);  // the first run's, whole
}

}  // namespace

// No shell sees a path: output names and a working folder holding `$`, backticks, quotes, spaces
// and a newline are written as named (fit.png drawn whole), and nothing they spell is run.
TEST(CliOutput, NoShellEverSeesAPath) {
  if (!swelldem::report::gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const auto dir = scratch_dir("cli_output_no_shell");
  const fs::path work = dir / "proj$1 `touch PWNED_CWD` $(touch PWNED_CWD2) 'q\"\nnl";
  fs::create_directories(work);
  const fs::path before = fs::current_path();
  fs::current_path(work);
  const std::vector<std::string> names{"r$(touch PWNED)", "r`touch PWNED2`", "r'a\" b", "r\nnl$HOME"};
  for (const auto& name : names) {
    const pid_t pid = swelldem::test::spawn_cli({"fit", kCompression, "--out", name}, dir / "log.txt");
    const auto ended = swelldem::test::wait_cli(pid);
    EXPECT_EQ(ended.code, 0) << name << "\n" << read(dir / "log.txt");
    EXPECT_GT(fs::file_size(work / name / "fit.png"), 1000u) << name;
    EXPECT_TRUE(fs::exists(work / name / "fit.json")) << name;
  }
  fs::current_path(before);
  const std::set<std::string> spelled{"PWNED", "PWNED2", "PWNED_CWD", "PWNED_CWD2"};
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(spelled.count(e.path().filename().string()), 0u) << e.path();
}

// A drawing cut short (a file size limit here, as a full disk does) is an error before the folder is
// moved into place: nothing is committed. The limit applies to swelldem and to gnuplot, its child.
TEST(CliOutput, AnImageCutShortIsNeverCommitted) {
  if (!swelldem::report::gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  const auto dir = scratch_dir("cli_output_cut_short");
  const auto r = swelldem::test::run_command("bash -c \"trap '' XFSZ; ulimit -f 20; exec " + swelldem::test::cli_path() +
                                             " simulate" + kSmall + "--out " + (dir / "sim").string() + "\"");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("cannot write 'curve.png': gnuplot's image is incomplete"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "sim"));
  EXPECT_EQ(top(dir), std::set<std::string>{});
}
