// report/vtk_scene.hpp — what a DEM snapshot shows in ParaView: the particles as points with
// their data, and the oedometer cell drawn around them, as VTK PolyData (report/vtk_polydata.hpp).
//
// Both are built from plain values (arrays of the particles' quantities, the cell's dimensions),
// not from an engine, so that any engine of either dimension is drawn by the same code: an engine
// hands over views of its arrays and the cell's size. Coordinates are the engine's own, in m: y is
// up in both dimensions; the 2D layer lies in the plane z = 0. A 3D snapshot (z given) carries its
// vectors whole: velocity, contact force and any further vector (the spin) as 3 components each;
// a 2D one writes the force as its magnitude, so that its files stay what they were. The cell in
// 2D is the walls present (the two sides, the base) and the plate as lines, across the layer; in
// 3D the cylinder's side as a surface of quads around its vertical axis, the base and the plate as
// horizontal discs. Each cell carries `body` (0 side walls, 1 base, 2 plate) so that ParaView can
// colour or hide them one by one.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "swelldem/report/vtk_polydata.hpp"

namespace swelldem::report {

// The x, y and z components of a per-particle vector.
using VectorSpans = std::array<std::span<const double>, 3>;

// The particles of one snapshot, n each (z, vz, fz empty in 2D: taken as 0; z given: a 3D snapshot).
struct ParticleArrays {
  std::span<const double> x, y, z;     // m, centre
  std::span<const double> vx, vy, vz;  // m/s
  std::span<const double> fx, fy, fz;  // N, contact force
  std::span<const double> r;           // m, radius
  double water_content = std::nan("");  // x of eqs. 1-3 (the same for every particle); NaN: unknown, not written
  std::vector<std::pair<std::string, std::span<const double>>> scalars;  // further per-particle values
  std::vector<std::pair<std::string, VectorSpans>> vectors;              // further per-particle 3-vectors
  bool three_d() const { return !z.empty(); }
};

// Points at the centres, one vertex each; point data radius, diameter, velocity (3 components),
// force (3D: the vector, 3 components; 2D: its magnitude), x (if known), the scalars, then the
// vectors (3 components each). Throws std::logic_error when a span's length is not the particle
// count.
PolyData particles_polydata(const ParticleArrays& a);

// The oedometer cell at one instant.
struct CellDimensions {
  int dimension = 2;
  double width = 0.0;        // m: in 2D the distance of the side walls (x = 0, x = width), in 3D the
                             // cylinder's diameter
  double axis_x = 0.0, axis_z = 0.0;  // m, 3D: the cylinder's axis, the vertical line through (axis_x, axis_z)
  double base = 0.0;         // m, height (y) of the base
  double plate = 0.0;        // m, height (y) of the plate's lower face
  double wall_height = 0.0;  // m, height of the drawn side walls above the base
  bool sides = true, bottom = true, has_plate = true;  // which bodies the scene has
};

// The cell's bodies as PolyData (cell data `body`); the cylinder drawn with `segments` sides.
PolyData cell_polydata(const CellDimensions& c, int segments = 72);

}  // namespace swelldem::report
