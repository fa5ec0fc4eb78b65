// report/vtk_series.hpp — a run's snapshots as a VTK time series in its results folder.
//
// Each frame is two PolyData files written when the frame is taken, `vtk/particles_<step>.vtp`
// and `vtk/cell_<step>.vtp` (the step with 9 digits, so that names sort in time), through the
// results folder's one writer (io/output.hpp: staged, committed whole with the run or not at all).
// The collection `run.pvd`, the file a user opens, lists every frame with its swelling step as
// time (steps strictly increase; x may repeat across the relaxation of one increment), the
// particles as part 0 and the cell as part 1. It is written once, after the run, by
// write_collection(): a run stopped by a guard still gets the frames it took.
#pragma once

#include <string>
#include <vector>

#include "swelldem/io/output.hpp"
#include "swelldem/report/vtk_polydata.hpp"

namespace swelldem::report {

class VtkSeries {
 public:
  // Frames go to OUT/vtk (created now), the collection to OUT/run.pvd.
  explicit VtkSeries(const io::OutputDir& out);
  void add_frame(long step, const PolyData& particles, const PolyData& cell);
  void write_collection() const;
  std::size_t frames() const { return entries_.size() / 2; }

 private:
  const io::OutputDir& out_;
  std::vector<PvdEntry> entries_;
};

}  // namespace swelldem::report
