// `swelldem simulate`: the files of a results folder, --json keys, --set and --force, VTK
// snapshots, a guard stop keeping the curve marked incomplete with exit 3, refused input with exit 2.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace {
using swelldem::test::run_cli;
using swelldem::test::scratch_dir;
namespace fs = std::filesystem;

const std::string kSmall = " --set n_particles=30 --set steps=2000 --set curve_points=4 --quiet ";

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CliSimulate, WritesTheResultsFolder) {
  const auto dir = scratch_dir("dem_cli_ok") / "run";
  const auto r = run_cli("simulate" + kSmall + "--force 0.2 --vtk-every 1000 --json --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"h0", "peak_dh_h0", "peak_x", "final_dh_h0", "steps", "wall_s", "particle_steps_per_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["scene"]["force"], 0.2);
  EXPECT_EQ(j["scene"]["n_particles"], 30);
  for (const char* f : {"curve.csv", "summary.json", "scene.toml", "curve.png"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "INCOMPLETE"));
  const std::string csv = read(dir / "curve.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "step,t,x,h,dh_h0,kinetic_energy,unbalanced_force,max_overlap_ratio,coordination");
  // VTK snapshots at swelling steps 0, 1000, 2000, legacy POLYDATA with radius and velocity.
  for (const char* f : {"particles_000000000.vtk", "particles_000001000.vtk", "particles_000002000.vtk"})
    ASSERT_TRUE(fs::exists(dir / "vtk" / f)) << f;
  const std::string vtk = read(dir / "vtk" / "particles_000001000.vtk");
  EXPECT_EQ(vtk.rfind("# vtk DataFile Version 3.0", 0), 0u);
  for (const char* part : {"DATASET POLYDATA", "POINTS 30 double", "VERTICES 30 60", "SCALARS radius double",
                           "VECTORS velocity double"})
    EXPECT_NE(vtk.find(part), std::string::npos) << part;
  // The scene written next to the results reproduces the run's parameters.
  EXPECT_NE(read(dir / "scene.toml").find("force = 0.2"), std::string::npos);
}

// --threads splits the swelling phase's engine: the same curve, byte for byte, for 1 and 2 threads.
TEST(CliSimulate, ThreadsDoNotChangeTheCurve) {
  std::string curve[2];
  for (int t = 1; t <= 2; ++t) {
    const auto dir = scratch_dir("dem_cli_threads") / fmt::format("t{}", t);
    const auto r = run_cli(fmt::format("simulate{}--no-plot --threads {} --out {}", kSmall, t, dir.string()));
    ASSERT_EQ(r.status, 0) << r.out;
    curve[t - 1] = read(dir / "curve.csv");
  }
  EXPECT_GT(curve[0].size(), 100u);
  EXPECT_EQ(curve[0], curve[1]);
  const auto bad_dir = scratch_dir("dem_cli_threads") / "bad";
  const auto bad = run_cli(fmt::format("simulate{}--threads -1 --out {}", kSmall, bad_dir.string()));
  EXPECT_EQ(bad.status, 2);  // a value refused by the option's range
  EXPECT_NE(bad.out.find("--threads"), std::string::npos) << bad.out;
}

TEST(CliSimulate, GuardStopKeepsTheCurveMarkedIncomplete) {
  const auto dir = scratch_dir("dem_cli_guard") / "run";
  const auto r = run_cli("simulate" + kSmall + "--no-plot --set beta_k=1e-4 --force 5 --out " + dir.string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("load too high for the softened stiffness"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(dir / "INCOMPLETE"));
  ASSERT_TRUE(fs::exists(dir / "curve.csv"));
  const auto j = nlohmann::json::parse(read(dir / "summary.json"));
  EXPECT_EQ(j["complete"], false);
  EXPECT_NE(j["stop_message"].get<std::string>().find("particle"), std::string::npos);
}

// One rule: an incomplete run never replaces a complete one. Into a folder holding an earlier
// complete run, a guard-stopped run exits 3 and leaves that run untouched; over an earlier
// incomplete run (or into a new folder) it writes its curve marked INCOMPLETE.
TEST(CliSimulate, AGuardStopNeverReplacesAnEarlierCompleteRun) {
  const auto dir = scratch_dir("dem_cli_guard_keep") / "run";
  ASSERT_EQ(run_cli("simulate" + kSmall + "--no-plot --force 0.2 --out " + dir.string()).status, 0);
  const std::string complete = read(dir / "curve.csv");
  const std::string stopping = "simulate" + kSmall + "--no-plot --set beta_k=1e-4 --force 5 --out " + dir.string();
  auto r = run_cli(stopping);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("earlier complete run, which is kept untouched"), std::string::npos) << r.out;
  EXPECT_EQ(read(dir / "curve.csv"), complete);
  EXPECT_FALSE(fs::exists(dir / "INCOMPLETE"));
  fs::remove_all(dir);
  ASSERT_EQ(run_cli(stopping).status, 3);
  ASSERT_TRUE(fs::exists(dir / "INCOMPLETE"));
  fs::remove(dir / "curve.csv");
  r = run_cli(stopping);  // over an earlier incomplete run: replaced
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_TRUE(fs::exists(dir / "curve.csv"));
  EXPECT_TRUE(fs::exists(dir / "INCOMPLETE"));
}

TEST(CliSimulate, RefusesBadInput) {
  const auto dir = scratch_dir("dem_cli_bad");
  auto r = run_cli("simulate --quiet --force 0 --out " + (dir / "a").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("F > 0"), std::string::npos) << r.out;
  r = run_cli("simulate --quiet --set frcition=1 --out " + (dir / "b").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("unknown scene key 'frcition'"), std::string::npos) << r.out;
  std::ofstream(dir / "bad.toml") << "force = 1.0\nwidht = 0.01\n";
  r = run_cli("simulate --quiet --config " + (dir / "bad.toml").string() + " --out " + (dir / "c").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("bad.toml:2:1"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "a"));  // nothing half-written
  EXPECT_FALSE(fs::exists(dir / "c"));
}

}  // namespace
