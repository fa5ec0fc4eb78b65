#include "swelldem/report/vtk_scene.hpp"

#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace swelldem::report {

namespace {

// Value i of an optional component (an empty span reads 0).
double at(std::span<const double> v, std::size_t i) { return v.empty() ? 0.0 : v[i]; }

void check_length(std::span<const double> v, std::size_t n, const std::string& name, bool optional) {
  if ((optional && v.empty()) || v.size() == n) return;
  throw std::logic_error(fmt::format("particle array '{}' has {} values for {} particles", name, v.size(), n));
}

void check_lengths(const ParticleArrays& a) {
  const std::size_t n = a.x.size();
  for (const auto& [v, name] : {std::pair{a.y, "y"}, {a.vx, "vx"}, {a.vy, "vy"}, {a.fx, "fx"}, {a.fy, "fy"}, {a.r, "r"}})
    check_length(v, n, name, false);
  for (const auto& [v, name] : {std::pair{a.z, "z"}, {a.vz, "vz"}, {a.fz, "fz"}}) check_length(v, n, name, true);
  for (const auto& [name, v] : a.scalars) check_length(v, n, name, false);
  for (const auto& [name, v] : a.vectors)
    for (const std::span<const double> c : v) check_length(c, n, name, false);
}

// The n 3-vectors of `v`, one tuple after the other.
VtkArray vector_array(const std::string& name, const VectorSpans& v, std::size_t n) {
  VtkArray out{name, 3, {}};
  out.values.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) out.values.insert(out.values.end(), {v[0][i], v[1][i], v[2][i]});
  return out;
}

}  // namespace

PolyData particles_polydata(const ParticleArrays& a) {
  check_lengths(a);
  const std::size_t n = a.x.size();
  PolyData d;
  VtkArray radius{"radius", 1, {}}, diameter{"diameter", 1, {}}, velocity{"velocity", 3, {}};
  VtkArray force{"force", a.three_d() ? 3 : 1, {}};
  for (std::size_t i = 0; i < n; ++i) {
    d.verts.add({d.add_point(a.x[i], a.y[i], at(a.z, i))});
    radius.values.push_back(a.r[i]);
    diameter.values.push_back(2.0 * a.r[i]);
    velocity.values.insert(velocity.values.end(), {a.vx[i], a.vy[i], at(a.vz, i)});
    if (a.three_d()) force.values.insert(force.values.end(), {a.fx[i], a.fy[i], a.fz[i]});
    else force.values.push_back(std::hypot(a.fx[i], a.fy[i], at(a.fz, i)));
  }
  d.point_data = {radius, diameter, velocity, force};
  if (!std::isnan(a.water_content)) d.point_data.push_back({"x", 1, std::vector<double>(n, a.water_content)});
  for (const auto& [name, v] : a.scalars) d.point_data.push_back({name, 1, {v.begin(), v.end()}});
  for (const auto& [name, v] : a.vectors) d.point_data.push_back(vector_array(name, v, n));
  return d;
}

namespace {

enum Body { side_walls = 0, base_body = 1, plate_body = 2 };

// A line from (x, h0) to (x1, h1) in the plane z = 0, of body b.
void add_line(PolyData& d, std::vector<double>& body, double x0, double h0, double x1, double h1, Body b) {
  d.lines.add({d.add_point(x0, h0, 0.0), d.add_point(x1, h1, 0.0)});
  body.push_back(b);
}

void layer_cell(PolyData& d, std::vector<double>& body, const CellDimensions& c) {
  const double top = c.base + c.wall_height;
  if (c.sides) {
    add_line(d, body, 0.0, c.base, 0.0, top, side_walls);
    add_line(d, body, c.width, c.base, c.width, top, side_walls);
  }
  if (c.bottom) add_line(d, body, 0.0, c.base, c.width, c.base, base_body);
  if (c.has_plate) add_line(d, body, 0.0, c.plate, c.width, c.plate, plate_body);
}

// A horizontal ring of `segments` points at height y around the cell's axis (radius width/2);
// returns the index of its first point.
std::int64_t add_ring(PolyData& d, const CellDimensions& c, double y, int segments) {
  const std::int64_t first = static_cast<std::int64_t>(d.point_count());
  const double R = 0.5 * c.width;
  for (int k = 0; k < segments; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / segments;
    d.add_point(c.axis_x + R * std::cos(phi), y, c.axis_z + R * std::sin(phi));
  }
  return first;
}

void add_disc(PolyData& d, std::vector<double>& body, const CellDimensions& c, double y, int segments, Body b) {
  const std::int64_t first = add_ring(d, c, y, segments);
  std::vector<std::int64_t> polygon;
  for (int k = 0; k < segments; ++k) polygon.push_back(first + k);
  d.polys.add(polygon);
  body.push_back(b);
}

void cylinder_cell(PolyData& d, std::vector<double>& body, const CellDimensions& c, int segments) {
  if (c.sides) {
    const std::int64_t low = add_ring(d, c, c.base, segments), high = add_ring(d, c, c.base + c.wall_height, segments);
    for (int k = 0; k < segments; ++k) {
      const int next = (k + 1) % segments;
      d.polys.add({low + k, low + next, high + next, high + k});
      body.push_back(side_walls);
    }
  }
  if (c.bottom) add_disc(d, body, c, c.base, segments, base_body);
  if (c.has_plate) add_disc(d, body, c, c.plate, segments, plate_body);
}

}  // namespace

PolyData cell_polydata(const CellDimensions& c, int segments) {
  if (c.dimension != 2 && c.dimension != 3) throw std::logic_error(fmt::format("cell of dimension {}", c.dimension));
  if (segments < 3) throw std::logic_error(fmt::format("a cylinder of {} segments", segments));
  PolyData d;
  std::vector<double> body;
  if (c.dimension == 2) layer_cell(d, body, c);
  else cylinder_cell(d, body, c, segments);
  d.cell_data.push_back({"body", 1, body});
  return d;
}

}  // namespace swelldem::report
