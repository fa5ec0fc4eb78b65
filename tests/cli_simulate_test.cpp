// `swelldem simulate`: the files of a results folder, --json keys, --set and --force, VTK
// snapshots, a guard stop keeping the curve marked incomplete with exit 3, refused input with exit 2.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/vtk_xml.hpp"

namespace {
using swelldem::test::run_cli;
using swelldem::test::scratch_dir;
namespace fs = std::filesystem;
using namespace swelldem::test;

const std::string kSmall = " --set n_particles=30 --set steps=2000 --set curve_points=4 --quiet ";

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The VTK series of a 30-particle run of 2000 steps with a frame every 1000: run.pvd lists particles
// (part 0) and cell (part 1) at steps 0, 1000, 2000; every particle's radius grows from frame 0 by
// eq. 1, r = r0 (1 + x)^(1/3) (alpha_r = 1, the softening leaves radii alone); the last frame's
// x and plate height are the curve's last point (the run ends at step 2000) and the cell's plate line.
void expect_vtk_series(const fs::path& dir, const std::string& curve_csv) {
  const XmlTree pvd(read(dir / "run.pvd"));
  const auto sets = elements(element(pvd.root(), "Collection"), "DataSet");
  ASSERT_EQ(sets.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(attribute(sets[k], "timestep"), std::to_string(1000 * (k / 2)));
    EXPECT_EQ(attribute(sets[k], "part"), std::to_string(k % 2));
    EXPECT_EQ(attribute(sets[k], "file"), fmt::format("vtk/{}_{:09d}.vtp", k % 2 ? "cell" : "particles", 1000 * (k / 2)));
  }
  const XmlTree first(read(dir / "vtk/particles_000000000.vtp")), last(read(dir / "vtk/particles_000002000.vtp"));
  const xmlNodePtr p0 = vtp_piece(first), p1 = vtp_piece(last);
  EXPECT_EQ(attribute(p1, "NumberOfPoints"), "30");
  EXPECT_EQ(attribute(p1, "NumberOfVerts"), "30");
  const auto field = element(element(last.root(), "PolyData"), "FieldData");
  const double x = data_array(field, "x").at(0), h = data_array(field, "plate_height").at(0);
  EXPECT_EQ(data_array(field, "step"), std::vector<double>{2000});
  const auto r0 = data_array(element(p0, "PointData"), "radius"), r1 = data_array(element(p1, "PointData"), "radius");
  ASSERT_EQ(r0.size(), 30u);
  ASSERT_EQ(r1.size(), 30u);
  for (std::size_t i = 0; i < 30; ++i) EXPECT_NEAR(r1[i] / r0[i], std::cbrt(1.0 + x), 1e-7) << i;
  EXPECT_EQ(data_array(element(p1, "PointData"), "x"), std::vector<double>(30, x));
  // The curve's last row: step,t,x,h,...
  const std::string row = curve_csv.substr(curve_csv.rfind('\n', curve_csv.size() - 2) + 1);
  std::vector<double> cols;
  std::stringstream in(row);
  for (std::string c; std::getline(in, c, ',');) cols.push_back(std::stod(c));
  ASSERT_GE(cols.size(), 4u);
  EXPECT_EQ(cols[0], 2000);
  EXPECT_NEAR(x, cols[2], 1e-8 * cols[2]);
  EXPECT_NEAR(h, cols[3], 1e-8 * cols[3]);
  const XmlTree cell(read(dir / "vtk/cell_000002000.vtp"));
  const xmlNodePtr c = vtp_piece(cell);
  EXPECT_EQ(attribute(c, "NumberOfLines"), "4");
  const auto pts = numbers(element(element(c, "Points"), "DataArray"));
  ASSERT_EQ(pts.size(), 24u);
  EXPECT_NEAR(pts[19], h, 1e-8 * h);  // the plate line, from (0, h, 0) to (width, h, 0)
  EXPECT_NEAR(pts[22], h, 1e-8 * h);
  EXPECT_EQ(pts[21], 0.016);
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
  expect_vtk_series(dir, csv);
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
