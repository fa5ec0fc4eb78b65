// report/record_figures.hpp — the compression records as read, drawn so a lab user can check them.
//
// A fit is only as good as the contact and the window each test's stiffness
// was measured on, and a lab user checks raw curves first. So beside fit.png
// the fit draws, per water content, every test's force–displacement record as
// the machine wrote it (the readings in air before contact included), with
// the detected contact, the end of the stiffness window (or the break it
// ended at) and the test's line k~ δ over it; and, when tests are cyclic, one
// figure of their branches (loading, hold, unloading) and of the loading and
// unloading stiffness against the cycle number: the paper's check that
// stiffness stays constant through the cycles. The records are drawn in the
// units of the file's columns; stiffness k in N/m², as the fit uses.
// Everything goes through report/plot.hpp (gnuplot, no shell).
//
// Usage:
//   for (const auto& name : report::write_record_figures(out, data)) ...   // curves_w4.05.png, ..., cycles.png
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "swelldem/fit/compression.hpp"
#include "swelldem/io/output.hpp"

namespace swelldem::report {

// The file name of group g's figure: "curves_w4.05.png" for a file with w in %,
// "curves_x0.0405.png" for one with x (the water content as %g).
std::string curves_figure_name(const fit::CompressionData& data, std::size_t group);

// Every test of group g, one panel each: the readings as read (grey), the
// points in the window (blue), the contact (green line, and the point
// (contact, tare)), the window's end (orange dashed; red at a break that
// ended it), the test's line from the contact to the window's end.
void plot_group_curves(const std::filesystem::path& out, const fit::CompressionData& data, std::size_t group);

// The cyclic tests (2 or more cycles): per water content their records from
// contact, net of the tare, each branch coloured by its kind; and the loading
// and unloading stiffness of every test against the cycle number with the
// mean per cycle. Call only when data.cycles.tests > 0.
void plot_cycles(const std::filesystem::path& out, const fit::CompressionData& data);

// Draws every group's curves figure and, with cyclic tests, cycles.png into
// the staged folder; returns the names written, in that order.
std::vector<std::string> write_record_figures(const io::OutputDir& out, const fit::CompressionData& data);

}  // namespace swelldem::report
