// `swelldem simulate`: the files of a results folder, --json keys, --set and --force, VTK
// snapshots, a guard stop keeping the curve marked incomplete with exit 3, refused input with exit 2.
#include <algorithm>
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

// The last row of a curve.csv (step,t,x,h,dh_h0,kinetic_energy,unbalanced_force,max_overlap_ratio,...).
std::vector<double> last_curve_row(const std::string& curve_csv) {
  const std::string row = curve_csv.substr(curve_csv.rfind('\n', curve_csv.size() - 2) + 1);
  std::vector<double> cols;
  std::stringstream in(row);
  for (std::string c; std::getline(in, c, ',');) cols.push_back(std::stod(c));
  return cols;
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
  const std::vector<double> cols = last_curve_row(curve_csv);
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

std::string components(xmlNodePtr point_data, const std::string& name) {
  for (const xmlNodePtr a : elements(point_data, "DataArray"))
    if (attribute(a, "Name") == name) return has_attribute(a, "NumberOfComponents") ? attribute(a, "NumberOfComponents") : "1";
  return "absent";
}

// The drawn cylinder's axis (the mean of its side's points in x and z: the rings are regular
// polygons about it), its radius (every point's distance to that axis) and its heights.
struct DrawnCylinder {
  double axis_x = 0, axis_z = 0, radius = 0, floor_y = 0, top_y = 0, plate_y = 0;
};
DrawnCylinder drawn_cylinder(const XmlTree& cell) {
  const xmlNodePtr piece = vtp_piece(cell);
  const auto p = numbers(element(element(piece, "Points"), "DataArray"));
  const auto body = data_array(element(piece, "CellData"), "body");
  const auto conn = data_array(element(piece, "Polys"), "connectivity");
  const auto off = data_array(element(piece, "Polys"), "offsets");
  DrawnCylinder c;
  std::vector<std::size_t> side;
  for (std::size_t k = 0; k < off.size(); ++k)
    for (auto i = static_cast<std::size_t>(k ? off[k - 1] : 0); i < static_cast<std::size_t>(off[k]); ++i) {
      const auto pt = 3 * static_cast<std::size_t>(conn[i]);
      if (body[k] == 0) side.push_back(pt);
      if (body[k] == 2) c.plate_y = p[pt + 1];
    }
  c.floor_y = c.top_y = p[side.at(0) + 1];
  for (const std::size_t pt : side) {
    c.axis_x += p[pt] / static_cast<double>(side.size()), c.axis_z += p[pt + 2] / static_cast<double>(side.size());
    c.floor_y = std::min(c.floor_y, p[pt + 1]), c.top_y = std::max(c.top_y, p[pt + 1]);
  }
  c.radius = std::hypot(p[side[0]] - c.axis_x, p[side[0] + 2] - c.axis_z);
  for (const std::size_t pt : side) EXPECT_NEAR(std::hypot(p[pt] - c.axis_x, p[pt + 2] - c.axis_z), c.radius, 1e-10);
  return c;
}

// A 3D run's frames: points in (x, y, z) spread across the cylinder, velocity, force and omega as
// 3-vectors, radii growing by eq. 1 between frames; the cell drawn where the engine has it (axis
// x = z = width/2, vertical, radius width/2, floor y = 0, plate at the curve's h, walls 1.5 times
// the first frame's plate high); every sphere inside it, within the run's largest overlap.
TEST(CliSimulate, A3DRunsFramesCarryZAndTheCylinderWhereTheEngineHasIt) {
  const auto dir = scratch_dir("dem_cli_vtk3d") / "run";
  const auto r = run_cli("simulate --set dimension=3 --set n_particles=150 --set steps=2000 --set curve_points=4 "
                         "--quiet --no-plot --vtk-every 1000 --json --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const double width = nlohmann::json::parse(r.out)["scene"]["width"].get<double>(), R = 0.5 * width;
  const std::vector<double> row = last_curve_row(read(dir / "curve.csv"));  // step 2000, the last frame
  ASSERT_EQ(row.at(0), 2000);
  const double x = row[2], h = row[3], overlap = row[7];
  const XmlTree first(read(dir / "vtk/particles_000000000.vtp")), last(read(dir / "vtk/particles_000002000.vtp"));
  const xmlNodePtr p0 = vtp_piece(first), p1 = vtp_piece(last), pd = element(p1, "PointData");
  for (const char* v : {"velocity", "force", "omega"}) EXPECT_EQ(components(pd, v), "3") << v;
  const auto r0 = data_array(element(p0, "PointData"), "radius"), r1 = data_array(pd, "radius");
  ASSERT_EQ(r1.size(), 150u);
  for (std::size_t i = 0; i < 150; ++i) EXPECT_NEAR(r1[i] / r0.at(i), std::cbrt(1.0 + x), 1e-7) << i;
  const XmlTree cell0(read(dir / "vtk/cell_000000000.vtp")), cell(read(dir / "vtk/cell_000002000.vtp"));
  const DrawnCylinder c = drawn_cylinder(cell);
  EXPECT_NEAR(c.axis_x, R, 1e-10);
  EXPECT_NEAR(c.axis_z, R, 1e-10);
  EXPECT_NEAR(c.radius, R, 1e-10);
  EXPECT_NEAR(c.floor_y, 0.0, 1e-15);
  EXPECT_NEAR(c.plate_y, h, 1e-8 * h);
  EXPECT_NEAR(c.top_y, 1.5 * drawn_cylinder(cell0).plate_y, 1e-8 * h);
  const auto pts = numbers(element(element(p1, "Points"), "DataArray"));
  double z_min = width, z_max = 0;
  for (std::size_t i = 0; i < 150; ++i) {
    const double rho = std::hypot(pts[3 * i] - c.axis_x, pts[3 * i + 2] - c.axis_z), y = pts[3 * i + 1];
    const double allowed = overlap * r1[i] + 1e-10;  // the largest overlap of the run's contacts
    EXPECT_LE(rho + r1[i] - R, allowed) << i;
    EXPECT_LE(r1[i] - y, allowed) << i;
    EXPECT_LE(y + r1[i] - h, allowed) << i;
    z_min = std::min(z_min, pts[3 * i + 2]), z_max = std::max(z_max, pts[3 * i + 2]);
  }
  EXPECT_GT(z_max - z_min, R);  // the spheres fill the cylinder's depth, not a plane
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
