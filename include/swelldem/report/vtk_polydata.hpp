// report/vtk_polydata.hpp — VTK's XML PolyData (.vtp) and the collection that makes a time series
// of such files (.pvd), the formats ParaView opens.
//
// A PolyData is points (x, y, z), cells that join them (vertices, lines, polygons) and named
// arrays per point, per cell and for the whole dataset. The value here holds exactly what the
// file holds, in the file's own layout (each cell kind as connectivity plus end offsets), so the
// text is a direct transcription and a reader of the file sees the arrays as they were built.
// Written as ASCII XML: a run's snapshots are a few thousand points, readable text costs little
// there, and the format needs no library (VTK itself is a very large dependency for a writer of a
// few elements). Numbers are printed with 9 significant digits (what a picture needs; the run's
// curves carry full precision). A series is one .pvd listing, per frame, its time and files;
// frames of several parts (particles, the cell) share a time and differ by part number, which
// ParaView shows as blocks of one dataset.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace swelldem::report {

// Named values with `components` numbers per tuple, tuples in point or cell order.
struct VtkArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

// Cells of one kind in the file's layout: the point indexes of every cell one after the other, and
// after each cell the end of its indexes in `connectivity`.
struct VtkCells {
  std::vector<std::int64_t> connectivity, offsets;
  std::size_t size() const { return offsets.size(); }
  void add(const std::vector<std::int64_t>& point_indexes);
};

struct PolyData {
  std::vector<double> points;  // x, y, z of every point
  VtkCells verts, lines, polys;
  std::vector<VtkArray> point_data;
  std::vector<VtkArray> cell_data;   // cells in the file's order: verts, then lines, then polys
  std::vector<VtkArray> field_data;  // values of the whole dataset (one tuple each)

  std::size_t point_count() const { return points.size() / 3; }
  std::size_t cell_count() const { return verts.size() + lines.size() + polys.size(); }
  // Appends a point and returns its index.
  std::int64_t add_point(double x, double y, double z);
};

// The .vtp text of `d`. Throws std::logic_error when an array's length does not match its points,
// cells or components (a programming error, not bad input).
std::string vtp_text(const PolyData& d);

// One file of a time series: its time value, its part (0, 1, ... for the datasets shown together
// at that time) and its path relative to the .pvd.
struct PvdEntry {
  double time = 0.0;
  int part = 0;
  std::string file;
};
// The .pvd text listing `entries` in the order given.
std::string pvd_text(const std::vector<PvdEntry>& entries);

}  // namespace swelldem::report
