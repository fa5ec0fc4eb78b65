#include "swelldem/report/vtk_series.hpp"

#include <filesystem>

#include <fmt/format.h>

namespace swelldem::report {

VtkSeries::VtkSeries(const io::OutputDir& out) : out_(out) { std::filesystem::create_directories(out.path("vtk")); }

void VtkSeries::add_frame(long step, const PolyData& particles, const PolyData& cell) {
  const std::string p = fmt::format("vtk/particles_{:09d}.vtp", step), c = fmt::format("vtk/cell_{:09d}.vtp", step);
  out_.write(p, vtp_text(particles));
  out_.write(c, vtp_text(cell));
  const double t = static_cast<double>(step);
  entries_.push_back({t, 0, p});
  entries_.push_back({t, 1, c});
}

void VtkSeries::write_collection() const { out_.write("run.pvd", pvd_text(entries_)); }

}  // namespace swelldem::report
