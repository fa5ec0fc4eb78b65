// report/vtk_scene.hpp — what a DEM snapshot shows in ParaView: the particles as points with
// their data, and the oedometer cell drawn around them, as VTK PolyData (report/vtk_polydata.hpp).
//
// Both are built from plain values (arrays of the particles' quantities, the cell's dimensions),
// not from an engine, so that any engine of either dimension is drawn by the same code: an engine
// hands over views of its arrays and the cell's size. Coordinates are the engine's own, in m: in
// 2D the layer lies in the plane z = 0 with y up; in 3D z is up. The cell in 2D is the walls
// present (the two sides, the base) and the plate as lines, across the layer; in 3D the cylinder's
// side as a surface of quads around the axis, the base and the plate as discs. Each cell carries
// `body` (0 side walls, 1 base, 2 plate) so that ParaView can colour or hide them one by one.
#pragma once

#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "swelldem/report/vtk_polydata.hpp"

namespace swelldem::report {

// The particles of one snapshot, n each (z, vz, fz empty in 2D: taken as 0).
struct ParticleArrays {
  std::span<const double> x, y, z;     // m, centre
  std::span<const double> vx, vy, vz;  // m/s
  std::span<const double> fx, fy, fz;  // N, contact force
  std::span<const double> r;           // m, radius
  double water_content = std::nan("");  // x of eqs. 1-3 (the same for every particle); NaN: unknown, not written
  std::vector<std::pair<std::string, std::span<const double>>> scalars;  // further per-particle values
};

// Points at the centres, one vertex each; point data radius, diameter, velocity (3 components),
// force (magnitude), x (if known) and the scalars. Throws std::logic_error when a span's length
// is not the particle count.
PolyData particles_polydata(const ParticleArrays& a);

// The oedometer cell at one instant.
struct CellDimensions {
  int dimension = 2;
  double width = 0.0;        // m: in 2D the distance of the side walls (x = 0, x = width), in 3D the
                             // cylinder's diameter (axis x = y = 0)
  double base = 0.0;         // m, height of the base
  double plate = 0.0;        // m, height of the plate's lower face
  double wall_height = 0.0;  // m, height of the drawn side walls above the base
  bool sides = true, bottom = true, has_plate = true;  // which bodies the scene has
};

// The cell's bodies as PolyData (cell data `body`); the cylinder drawn with `segments` sides.
PolyData cell_polydata(const CellDimensions& c, int segments = 72);

}  // namespace swelldem::report
