// report/vtk_polydata.hpp and report/vtk_scene.hpp: the .vtp and .pvd texts, read back by libxml2
// (tests/support/vtk_xml.hpp), hold the particles' and the cell's counts, coordinates and arrays.
#include "swelldem/report/vtk_scene.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "support/vtk_xml.hpp"
#include "swelldem/report/vtk_polydata.hpp"

namespace {
using namespace swelldem::report;
using namespace swelldem::test;

// The writer prints 9 significant digits.
void expect_values(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-8 * std::abs(want[i]) + 1e-300) << i;
}

// Three spheres in 3D.
struct Three {
  std::vector<double> x{0.001, -0.002, 0.0035}, y{0.0005, 0.004, -0.003}, z{0.0011, 0.0022, 0.0033};
  std::vector<double> vx{0.1, -0.2, 0.3}, vy{1e-3, 2e-3, -3e-3}, vz{-0.5, 0.0, 0.25};
  std::vector<double> fx{3.0, 0.0, -1.0}, fy{4.0, 0.0, 2.0}, fz{12.0, 0.0, -2.0};
  std::vector<double> r{3.2e-4, 3.6e-4, 4.0e-4}, k{4.29e8, 4.0e8, 3.9e8};
  std::vector<double> wx{1.0, 2.0, 3.0}, wy{-4.0, -5.0, -6.0}, wz{7.0, 8.0, 9.0};
  ParticleArrays arrays(bool three_d) const {
    ParticleArrays a;
    a.x = x, a.y = y, a.vx = vx, a.vy = vy, a.fx = fx, a.fy = fy, a.r = r;
    if (three_d) a.z = z, a.vz = vz, a.fz = fz, a.vectors = {{"omega", {wx, wy, wz}}};
    a.water_content = 0.25;
    a.scalars = {{"stiffness", k}};
    return a;
  }
};

TEST(VtkScene, ParticlesAreVerticesWithTheirData) {
  const Three t;
  const XmlTree tree(vtp_text(particles_polydata(t.arrays(true))));
  const xmlNodePtr piece = vtp_piece(tree);
  EXPECT_EQ(attribute(piece, "NumberOfPoints"), "3");
  EXPECT_EQ(attribute(piece, "NumberOfVerts"), "3");
  EXPECT_EQ(attribute(piece, "NumberOfLines"), "0");
  EXPECT_EQ(attribute(piece, "NumberOfPolys"), "0");
  const xmlNodePtr points = element(element(piece, "Points"), "DataArray");
  EXPECT_EQ(attribute(points, "NumberOfComponents"), "3");
  expect_values(numbers(points), {0.001, 0.0005, 0.0011, -0.002, 0.004, 0.0022, 0.0035, -0.003, 0.0033});
  const xmlNodePtr verts = element(piece, "Verts");
  EXPECT_EQ(data_array(verts, "connectivity"), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(data_array(verts, "offsets"), (std::vector<double>{1, 2, 3}));
  const xmlNodePtr pd = element(piece, "PointData");
  expect_values(data_array(pd, "radius"), t.r);
  expect_values(data_array(pd, "diameter"), {6.4e-4, 7.2e-4, 8.0e-4});
  expect_values(data_array(pd, "velocity"), {0.1, 1e-3, -0.5, -0.2, 2e-3, 0.0, 0.3, -3e-3, 0.25});
  expect_values(data_array(pd, "force"), {3.0, 4.0, 12.0, 0.0, 0.0, 0.0, -1.0, 2.0, -2.0});  // 3D: the vectors
  expect_values(data_array(pd, "x"), {0.25, 0.25, 0.25});
  expect_values(data_array(pd, "stiffness"), t.k);
  expect_values(data_array(pd, "omega"), {1.0, -4.0, 7.0, 2.0, -5.0, 8.0, 3.0, -6.0, 9.0});
  std::vector<std::string> names, components;
  for (const xmlNodePtr a : elements(pd, "DataArray")) {
    names.push_back(attribute(a, "Name"));
    components.push_back(has_attribute(a, "NumberOfComponents") ? attribute(a, "NumberOfComponents") : "1");
  }
  EXPECT_EQ(names, (std::vector<std::string>{"radius", "diameter", "velocity", "force", "x", "stiffness", "omega"}));
  EXPECT_EQ(components, (std::vector<std::string>{"1", "1", "3", "3", "1", "1", "3"}));
}

TEST(VtkScene, ALayerLiesInThePlaneZ0AndAnUnknownXIsNotWritten) {
  const Three t;
  ParticleArrays a = t.arrays(false);
  a.water_content = std::nan("");
  const XmlTree tree(vtp_text(particles_polydata(a)));
  const xmlNodePtr piece = vtp_piece(tree);
  const std::vector<double> p = numbers(element(element(piece, "Points"), "DataArray"));
  ASSERT_EQ(p.size(), 9u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p[3 * i + 2], 0.0);
  expect_values(data_array(element(piece, "PointData"), "force"), {5.0, 0.0, std::sqrt(5.0)});
  EXPECT_THROW(data_array(element(piece, "PointData"), "x"), std::runtime_error);
}

TEST(VtkScene, ArraysOfAnotherLengthAreRefused) {
  const Three t;
  ParticleArrays a = t.arrays(true);
  const std::vector<double> two{1.0, 2.0};
  a.vz = two;
  EXPECT_THROW(particles_polydata(a), std::logic_error);
  a = t.arrays(true);
  a.vectors = {{"omega", {t.wx, two, t.wz}}};
  EXPECT_THROW(particles_polydata(a), std::logic_error);
  PolyData d;
  d.add_point(0, 0, 0);
  d.point_data.push_back({"v", 3, {1.0, 2.0}});
  EXPECT_THROW(vtp_text(d), std::logic_error);
  d.point_data.clear();
  d.lines.add({0, 1});  // point 1 does not exist
  EXPECT_THROW(vtp_text(d), std::logic_error);
}

TEST(VtkScene, TheLayerCellIsItsWallsBaseAndPlateAsLines) {
  const CellDimensions c{.dimension = 2, .width = 0.016, .base = 0.0, .plate = 0.0075, .wall_height = 0.012};
  const XmlTree tree(vtp_text(cell_polydata(c)));
  const xmlNodePtr piece = vtp_piece(tree);
  EXPECT_EQ(attribute(piece, "NumberOfLines"), "4");
  EXPECT_EQ(attribute(piece, "NumberOfPolys"), "0");
  EXPECT_EQ(data_array(element(piece, "CellData"), "body"), (std::vector<double>{0, 0, 1, 2}));
  EXPECT_EQ(data_array(element(piece, "Lines"), "offsets"), (std::vector<double>{2, 4, 6, 8}));
  // Left wall, right wall, base, plate: the ends of each line, in the plane z = 0.
  expect_values(numbers(element(element(piece, "Points"), "DataArray")),
                {0, 0, 0, 0, 0.012, 0, 0.016, 0, 0, 0.016, 0.012, 0, 0, 0, 0, 0.016, 0, 0, 0, 0.0075, 0, 0.016, 0.0075, 0});
}

// The cylinder's side, of n quads, has the lateral area of a regular n-gon prism, n 2R sin(pi/n) H;
// each disc the area of the n-gon, (n/2) R^2 sin(2 pi/n).
double polygon_area(const std::vector<double>& p, const std::vector<double>& conn, std::size_t first, std::size_t n) {
  double ax = 0, ay = 0, az = 0;  // half the sum of the cross products of consecutive corners from the first
  auto corner = [&](std::size_t k) { return static_cast<std::size_t>(conn[first + k]) * 3; };
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const std::size_t o = corner(0), a = corner(k), b = corner(k + 1);
    const double ux = p[a] - p[o], uy = p[a + 1] - p[o + 1], uz = p[a + 2] - p[o + 2];
    const double vx = p[b] - p[o], vy = p[b + 1] - p[o + 1], vz = p[b + 2] - p[o + 2];
    ax += uy * vz - uz * vy, ay += uz * vx - ux * vz, az += ux * vy - uy * vx;
  }
  return 0.5 * std::sqrt(ax * ax + ay * ay + az * az);
}

// The cylinder stands on its vertical axis (y up) through (axis_x, axis_z): every point at R from
// it, the side's rings at the base and at the top of the drawn walls, the discs at the base and
// the plate.
TEST(VtkScene, TheCylinderCellIsASideSurfaceAndTwoDiscsAboutItsVerticalAxis) {
  const int n = 12;
  const double R = 0.008, H = 0.02, plate = 0.009, ax = 0.008, az = 0.0065, base = 0.001;
  const CellDimensions c{.dimension = 3, .width = 2 * R, .axis_x = ax, .axis_z = az, .base = base, .plate = plate,
                         .wall_height = H};
  const XmlTree tree(vtp_text(cell_polydata(c, n)));
  const xmlNodePtr piece = vtp_piece(tree);
  EXPECT_EQ(attribute(piece, "NumberOfPoints"), std::to_string(4 * n));  // two rings of the side, two discs
  EXPECT_EQ(attribute(piece, "NumberOfPolys"), std::to_string(n + 2));
  std::vector<double> body(n, 0.0);
  body.insert(body.end(), {1.0, 2.0});
  EXPECT_EQ(data_array(element(piece, "CellData"), "body"), body);
  const std::vector<double> p = numbers(element(element(piece, "Points"), "DataArray"));
  const double ring_y[4] = {base, base + H, base, plate};  // side low, side high, base disc, plate disc
  const double printed = 1e-8 * (ax + R);  // 9 significant digits of coordinates up to ax + R
  for (int i = 0; i < 4 * n; ++i) {
    EXPECT_NEAR(std::hypot(p[3 * i] - ax, p[3 * i + 2] - az), R, printed) << i;
    EXPECT_NEAR(p[3 * i + 1], ring_y[i / n], 1e-12) << i;
  }
  const xmlNodePtr polys = element(piece, "Polys");
  const std::vector<double> conn = data_array(polys, "connectivity"), off = data_array(polys, "offsets");
  ASSERT_EQ(off.size(), static_cast<std::size_t>(n + 2));
  double side = 0;
  for (int k = 0; k < n; ++k) side += polygon_area(p, conn, 4 * k, 4);
  EXPECT_NEAR(side, n * 2 * R * std::sin(std::numbers::pi / n) * H, 1e-8 * side);
  const double disc = 0.5 * n * R * R * std::sin(2 * std::numbers::pi / n);
  EXPECT_NEAR(polygon_area(p, conn, 4 * n, n), disc, 1e-8 * disc);
  EXPECT_NEAR(polygon_area(p, conn, 5 * n, n), disc, 1e-8 * disc);
  EXPECT_NEAR(p[3 * static_cast<std::size_t>(conn[5 * n]) + 1], plate, 1e-12);  // the plate disc's height
}

TEST(VtkScene, ACollectionListsEveryFileWithItsTimeAndPart) {
  const std::string text = pvd_text({{0, 0, "vtk/p_0.vtp"}, {0, 1, "vtk/c_0.vtp"}, {250, 0, "vtk/a&b <1>.vtp"}});
  const XmlTree tree(text);
  EXPECT_EQ(attribute(tree.root(), "type"), "Collection");
  const auto sets = elements(element(tree.root(), "Collection"), "DataSet");
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(attribute(sets[1], "part"), "1");
  EXPECT_EQ(attribute(sets[2], "timestep"), "250");
  EXPECT_EQ(attribute(sets[2], "file"), "vtk/a&b <1>.vtp");  // escaped in the file, as written once parsed
}

}  // namespace
