// Tests for include/swelldem/distribute/distribute.hpp under mpirun (MPI build only): a sweep, an ensemble
// (calibrate), a set of packings and an inference (a series of calls, one per round and curve)
// give the same bytes on 1, 2 and 3 ranks as without mpirun and as the build without MPI
// (SWELLDEM_SERIAL_CLI, when set); a guard stop under MPI is reported with its index and the rest
// completes; an error on rank 0 between two calls of a series ends every rank with its exit code;
// a rank that dies fails the job and leaves no output.
// The run facts (ranks, threads, wall times, the date) are the only differences allowed.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;

namespace swelldem {
namespace {

// Under `timeout`: a rank left waiting would hang the job, and that must fail the test, not CI.
std::string mpirun(int np) {
  return "timeout 300 " + std::string(SWELLDEM_MPIEXEC) + " --oversubscribe" + (::geteuid() == 0 ? " --allow-run-as-root" : "") +
         " -np " + std::to_string(np) + " ";
}

// The build without MPI when given, else this build outside mpirun (one rank).
std::string serial_cli() {
  const std::string s = SWELLDEM_SERIAL_CLI;
  return s.empty() ? std::string(SWELLDEM_CLI) : s;
}

// A JSON file without the run facts.
std::string without_run_facts(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  const std::set<std::string> facts = {"ranks", "threads", "wall_s", "date", "particle_steps_per_s", "seconds"};
  auto strip = [&](auto& self, nlohmann::json& v) -> void {
    if (v.is_object()) {
      for (const auto& f : facts) v.erase(f);
      for (auto& [k, e] : v.items()) self(self, e);
    } else if (v.is_array()) {
      for (auto& e : v) self(self, e);
    }
  };
  strip(strip, j);
  return j.dump(1);
}

// report.md without its run facts: calibrate's first line ("Made by ... on DATE (wall time, ranks,
// threads)"); infer's date ("YYYY-MM-DD hh:mm:ss UTC") and wall time ("N s in all").
std::string without_made_by(const std::string& md) {
  static const std::regex date(R"(\d{4}-\d{2}-\d{2} \d{2}:\d{2}:\d{2} UTC)"), wall(R"([0-9.]+ s in all)");
  std::istringstream in(md);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("Made by", 0) != 0) out += std::regex_replace(std::regex_replace(line, date, "DATE"), wall, "WALL") + "\n";
  return out;
}

// The files that state how a run was made (ranks, threads, wall and solver times, the date); every
// other file carries none.
const std::set<std::string> kRunFactFiles = {"calibrate.json", "fit.json", "report.md", "sweep.json", "prepare.json",
                                             "infer.json"};

// Every file of `a` equals the one of `b` byte for byte, except those of kRunFactFiles, which
// equal it once their run facts are taken out. Returns how many files were compared byte for byte.
std::size_t expect_same_folder(const fs::path& a, const fs::path& b) {
  std::set<std::string> names_a, names_b;
  for (const auto& e : fs::directory_iterator(a)) names_a.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(b)) names_b.insert(e.path().filename().string());
  EXPECT_EQ(names_a, names_b) << a << " vs " << b;
  std::size_t bytewise = 0;
  for (const auto& n : names_a) {
    if (names_b.count(n) == 0) continue;
    const std::string x = test::read_file(a / n), y = test::read_file(b / n);
    if (n == "report.md") EXPECT_EQ(without_made_by(x), without_made_by(y)) << n;
    else if (kRunFactFiles.count(n) != 0) EXPECT_EQ(without_run_facts(x), without_run_facts(y)) << n;
    else {
      EXPECT_TRUE(x == y) << n << " differs between " << a << " and " << b;
      ++bytewise;
    }
  }
  return bytewise;
}

// Nothing in `dir` but the named entries (no staging folder of any rank left behind).
void expect_only(const fs::path& dir, const std::set<std::string>& names) {
  std::set<std::string> found;
  for (const auto& e : fs::directory_iterator(dir)) found.insert(e.path().filename().string());
  EXPECT_EQ(found, names) << dir;
}

const std::string kSweep = " sweep --quiet --no-plot --threads 1 --set n_particles=24 --set width=4e-3 "
                           "--set steps=4000 --set curve_points=8 --forces 0.05 0.2 0.6 1.5 ";

TEST(DistributeMpi, SweepSameBytesOnOneTwoThreeRanksAndWithoutMpi) {
  const auto dir = test::scratch_dir("mpi_sweep");
  auto r = test::run_command(serial_cli() + kSweep + "--out " + (dir / "serial").string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (int np : {1, 2, 3}) {
    const auto out = dir / ("np" + std::to_string(np));
    r = test::run_command(mpirun(np) + SWELLDEM_CLI + kSweep + "--json --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(expect_same_folder(dir / "serial", out), 6u);  // curve_F*N.csv (4), sweep.csv, .swelldem-files
    const auto j = nlohmann::json::parse(r.out);  // one JSON object: the other ranks print nothing
    EXPECT_EQ(j["ranks"], np);
    EXPECT_EQ(j["threads"], 1);
    EXPECT_EQ(nlohmann::json::parse(test::read_file(out / "sweep.json"))["ranks"], np);
  }
  expect_only(dir, {"serial", "np1", "np2", "np3"});
}

TEST(DistributeMpi, EnsembleSameBytesOnOneTwoThreeRanksAndWithoutMpi) {
  const auto dir = test::scratch_dir("mpi_ensemble");
  const std::string args = " calibrate --quiet --no-plot --members 5 --threads 2 --force 0.2 --tau-h 5 "
                           "--set n_particles=24 --set width=4e-3 --out ";
  auto r = test::run_command(serial_cli() + args + (dir / "serial").string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (int np : {1, 2, 3}) {
    const auto out = dir / ("np" + std::to_string(np));
    r = test::run_command(mpirun(np) + SWELLDEM_CLI + args + out.string());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("ranks: " + std::to_string(np) + ", threads: 2"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("swelldem calibrate"), r.out.rfind("swelldem calibrate")) << "printed twice:\n" << r.out;
    // band.csv, members.csv, residuals.csv, fit_residuals.csv, scene.toml, .swelldem-files
    EXPECT_EQ(expect_same_folder(dir / "serial", out), 6u);
    const auto j = nlohmann::json::parse(test::read_file(out / "calibrate.json"));
    EXPECT_EQ(j["ranks"], np);
    EXPECT_EQ(j["threads"], 2);
  }
  expect_only(dir, {"serial", "np1", "np2", "np3"});
}

TEST(DistributeMpi, PackingsSameBytesOnTwoRanks) {
  const auto dir = test::scratch_dir("mpi_prepare");
  const std::string args = " prepare --quiet --count 3 --threads 1 --set n_particles=24 --set width=4e-3 --out ";
  auto r = test::run_command(serial_cli() + args + (dir / "serial").string());
  ASSERT_EQ(r.status, 0) << r.out;
  r = test::run_command(mpirun(2) + SWELLDEM_CLI + args + (dir / "np2").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(expect_same_folder(dir / "serial", dir / "np2"), 4u);  // packing_1..3.json, .swelldem-files
  EXPECT_TRUE(fs::exists(dir / "np2" / "packing_3.json"));  // seeds 1, 2, 3
}

// How often `needle` occurs in `text`.
std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// A small inference on two curves at two forces (each call of the series names its curve), one
// free parameter: 2 x 9 points x 4 packings = 72 DEM runs in 4 calls (2 rounds per curve).
std::string infer_args(double second_force, int budget = 72) {
  const std::string measured = std::string(SWELLDEM_SOURCE_DIR) + "/data/oedometer/measured_F5N_beta0.03.csv";
  return fmt::format(" infer --quiet --no-plot --threads 1 --params gamma_k --tau-h 6 --noise-sd 0.001 --budget {} ",
                     budget) +
         "--set n_particles=24 --set width=4e-3 --measured " + measured + " --force 0.2 --measured " + measured +
         fmt::format(" --force {} ", second_force);
}

TEST(DistributeMpi, InferSameBytesOnOneTwoThreeRanksAndWithoutMpi) {
  const auto dir = test::scratch_dir("mpi_infer");
  auto r = test::run_command(serial_cli() + infer_args(0.3) + "--out " + (dir / "serial").string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (int np : {1, 2, 3}) {
    const auto out = dir / ("np" + std::to_string(np));
    r = test::run_command(mpirun(np) + SWELLDEM_CLI + infer_args(0.3) + "--json --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);  // one JSON object: the other ranks print nothing
    EXPECT_EQ(j["ranks"], np);
    EXPECT_EQ(j["dem_runs"], 72);
    // posterior.csv, compression_posterior.csv, predictive.csv, design.csv, scene.toml, .swelldem-files
    EXPECT_EQ(expect_same_folder(dir / "serial", out), 6u);
    EXPECT_EQ(nlohmann::json::parse(test::read_file(out / "infer.json"))["ranks"], np);
  }
  expect_only(dir, {"serial", "np1", "np2", "np3"});
}

// At 5 N this small layer cannot carry the load: every member of the second curve's first round
// (the second call) stops, and rank 0 fails on it while the other ranks wait for the third call.
TEST(DistributeMpi, InferErrorOnRankZeroBetweenCallsEndsEveryRankOnce) {
  const auto dir = test::scratch_dir("mpi_infer_error");
  const auto serial = test::run_command(serial_cli() + infer_args(5) + "--out " + (dir / "serial").string());
  EXPECT_EQ(serial.status, 3) << serial.out;
  const std::string cause = "no parameter point has two complete member runs";
  EXPECT_EQ(count(serial.out, cause), 1u) << serial.out;
  for (int np : {2, 3}) {
    const auto r = test::run_command(mpirun(np) + SWELLDEM_CLI + infer_args(5) + "--out " + (dir / "np").string());
    EXPECT_EQ(r.status, 3) << r.out;
    EXPECT_EQ(count(r.out, cause), 1u) << r.out;
  }
  expect_only(dir, {});
}

// Refusals before any DEM run: a budget below the design's need, on every rank alike; an output
// folder refused by rank 0 alone (the other ranks prepare the packings and wait in the series).
TEST(DistributeMpi, InferRefusalsPrintedOnceAndEveryRankEnds) {
  const auto dir = test::scratch_dir("mpi_infer_refusal");
  auto r = test::run_command(mpirun(2) + SWELLDEM_CLI + infer_args(0.3, 40) + "--out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(count(r.out, "--budget: a budget of 40 "), 1u) << r.out;
  fs::create_directories(dir / "theirs");
  std::ofstream(dir / "theirs" / "notes.txt") << "not swelldem's\n";
  r = test::run_command(mpirun(3) + SWELLDEM_CLI + infer_args(0.3) + "--out " + (dir / "theirs").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(count(r.out, "which no earlier swelldem run wrote there"), 1u) << r.out;
  expect_only(dir, {"theirs"});
  expect_only(dir / "theirs", {"notes.txt"});
}

TEST(DistributeMpi, GuardStopReportedWithItsIndexAndTheRestCompletes) {
  const auto dir = test::scratch_dir("mpi_guard");
  // Softened to beta_k = 1e-4, the packing cannot carry 5 N: run 1 stops, run 0 (0.05 N) completes.
  const std::string args = " sweep --quiet --no-plot --threads 1 --set n_particles=30 --set steps=2000 "
                           "--set curve_points=4 --set beta_k=1e-4 --forces 0.05 5 --out ";
  const auto serial = test::run_command(serial_cli() + args + (dir / "serial").string());
  const auto r = test::run_command(mpirun(2) + SWELLDEM_CLI + args + (dir / "np2").string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_EQ(serial.status, 3) << serial.out;
  EXPECT_NE(r.out.find("run 1 (F = 5 N) stopped: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("load too high for the softened stiffness"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("run 0 "), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_file(dir / "np2" / "sweep.json"));
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["complete"], true);
  EXPECT_EQ(j["runs"][1]["complete"], false);
  // curve_F*N.csv (2), sweep.csv, INCOMPLETE (naming the stopped force), .swelldem-files
  EXPECT_EQ(expect_same_folder(dir / "serial", dir / "np2"), 5u);
  EXPECT_TRUE(fs::exists(dir / "np2" / "INCOMPLETE"));
}

// An ensemble member that a guard stops (at 2 N this small layer's member 0 reaches an overlap
// of 0.8 to 0.85 of the smaller radius late in swelling, every other member less than 0.8: with
// the overlap guard at 0.8, member 0 alone stops) is left out of the band, named once with its
// index, and the outputs are the serial run's byte for byte.
TEST(DistributeMpi, EnsembleMemberStoppedByAGuardLeftOutAlikeOnTwoRanks) {
  const auto dir = test::scratch_dir("mpi_ensemble_guard");
  const std::string args = " calibrate --quiet --no-plot --members 6 --threads 1 --force 2 --tau-h 5 "
                           "--set n_particles=24 --set width=4e-3 --set overlap_guard=0.8 --out ";
  const auto serial = test::run_command(serial_cli() + args + (dir / "serial").string());
  ASSERT_EQ(serial.status, 0) << serial.out;
  const auto r = test::run_command(mpirun(2) + SWELLDEM_CLI + args + (dir / "np2").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(count(r.out, "member 0 stopped by a stability guard"), 1u) << r.out;
  EXPECT_EQ(r.out.find("member 1 stopped"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_file(dir / "np2" / "calibrate.json"));
  EXPECT_EQ(j["members"], 6);
  EXPECT_EQ(j["members_complete"], 5);
  ASSERT_EQ(j["stopped"].size(), 1u);
  EXPECT_EQ(j["stopped"][0]["index"], 0);
  EXPECT_NE(j["stopped"][0]["stop_message"].get<std::string>().find("overlap"), std::string::npos);
  EXPECT_EQ(test::read_file(dir / "np2" / "members.csv").rfind("x,member_1,", 0), 0u);  // member 0 left out
  EXPECT_EQ(expect_same_folder(dir / "serial", dir / "np2"), 6u);
}

TEST(DistributeMpi, RefusalOnRankZeroAloneEndsEveryRankWithOneMessage) {
  // Rank 0 alone claims the output folder; the other ranks wait for it and must be let go.
  const auto dir = test::scratch_dir("mpi_refusal");
  fs::create_directories(dir / "theirs");
  std::ofstream(dir / "theirs" / "notes.txt") << "not swelldem's\n";
  const auto r = test::run_command(mpirun(3) + SWELLDEM_CLI + kSweep + "--out " + (dir / "theirs").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(count(r.out, "which no earlier swelldem run wrote there"), 1u) << r.out;
  EXPECT_EQ(test::read_file(dir / "theirs" / "notes.txt"), "not swelldem's\n");
  expect_only(dir, {"theirs"});
  expect_only(dir / "theirs", {"notes.txt"});
}

TEST(DistributeMpi, InputErrorOnEveryRankPrintedOnce) {
  const auto dir = test::scratch_dir("mpi_input_error");
  const auto r = test::run_command(mpirun(2) + SWELLDEM_CLI + kSweep + "--set n_particles=-3 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(count(r.out, "n_particles = -3 must be >= 1"), 1u) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(DistributeMpi, CommandWithoutMembersRunsOnRankZeroAlone) {
  const auto dir = test::scratch_dir("mpi_alone");
  const auto r = test::run_command(mpirun(2) + SWELLDEM_CLI + " model1d --json --x-max 0.4 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("'model1d' runs on rank 0 alone"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "out"));
}

TEST(DistributeMpi, RankThatDiesFailsTheJobWithNoOutput) {
  const auto dir = test::scratch_dir("mpi_death");
  // A sweep long enough to be caught running; one rank (a child of mpirun) is killed.
  const std::string cmd = mpirun(2).substr(std::string("timeout 300 ").size()) + SWELLDEM_CLI +
                          " sweep --quiet --no-plot --threads 1 --set n_particles=60 --forces 0.1 0.2 0.3 0.4 --out " +
                          (dir / "out").string();
  const std::string script = "( " + cmd + " ) > " + (dir / "log").string() + " 2>&1 & job=$!; "
                             "for k in $(seq 100); do sleep 0.1; n=$(pgrep -P $job | wc -l); [ $n -ge 2 ] && break; done; "
                             "sleep 1; kill -KILL $(pgrep -P $job | tail -n 1); wait $job";
  const auto r = test::run_command("timeout 300 bash -c '" + script + "'");
  const std::string log = test::read_file(dir / "log");
  EXPECT_NE(r.status, 0) << log;
  EXPECT_NE(log.find("signal 9"), std::string::npos) << log;  // mpirun names the rank that died and why
  expect_only(dir, {"log"});                                   // no output folder, no staging folder
}

}  // namespace
}  // namespace swelldem
