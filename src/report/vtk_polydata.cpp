#include "swelldem/report/vtk_polydata.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace swelldem::report {

void VtkCells::add(const std::vector<std::int64_t>& point_indexes) {
  connectivity.insert(connectivity.end(), point_indexes.begin(), point_indexes.end());
  offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
}

std::int64_t PolyData::add_point(double x, double y, double z) {
  points.insert(points.end(), {x, y, z});
  return static_cast<std::int64_t>(point_count() - 1);
}

namespace {

// A string that XML keeps as written inside an attribute's quotes.
std::string xml_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ascii_values(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.9g}", i % 6 == 0 ? "\n" : " ", v[i]);
  return s + "\n";
}

std::string ascii_values(const std::vector<std::int64_t>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i % 12 == 0 ? "\n" : " ", v[i]);
  return s + "\n";
}

template <class T>
std::string data_array(const std::string& type, const std::string& name, int components, const std::vector<T>& v) {
  std::string attrs = fmt::format("type=\"{}\"", type);
  if (!name.empty()) attrs += fmt::format(" Name=\"{}\"", xml_escaped(name));
  if (components != 1) attrs += fmt::format(" NumberOfComponents=\"{}\"", components);
  return fmt::format("<DataArray {} format=\"ascii\">{}</DataArray>\n", attrs, ascii_values(v));
}

std::string arrays(const std::string& element, const std::vector<VtkArray>& list, std::size_t tuples) {
  std::string s = fmt::format("<{}>\n", element);
  for (const VtkArray& a : list) {
    if (a.components < 1 || a.values.size() != tuples * static_cast<std::size_t>(a.components))
      throw std::logic_error(fmt::format("VTK array '{}': {} values for {} tuples of {}", a.name, a.values.size(),
                                         tuples, a.components));
    s += data_array("Float64", a.name, a.components, a.values);
  }
  return s + fmt::format("</{}>\n", element);
}

std::string cells(const std::string& element, const VtkCells& c) {
  return fmt::format("<{}>\n{}{}</{}>\n", element, data_array("Int64", "connectivity", 1, c.connectivity),
                     data_array("Int64", "offsets", 1, c.offsets), element);
}

void check_cells(const VtkCells& c, std::size_t points) {
  for (const std::int64_t i : c.connectivity)
    if (i < 0 || static_cast<std::size_t>(i) >= points)
      throw std::logic_error(fmt::format("VTK cell point {} out of {} points", i, points));
  if (!c.offsets.empty() && c.offsets.back() != static_cast<std::int64_t>(c.connectivity.size()))
    throw std::logic_error("VTK cell offsets do not end with the connectivity");
}

// Field data are arrays of one tuple; VTK reads their length from NumberOfTuples.
std::string field_data(const std::vector<VtkArray>& list) {
  if (list.empty()) return "";
  std::string s = "<FieldData>\n";
  for (const VtkArray& a : list) {
    if (a.components < 1 || a.values.size() != static_cast<std::size_t>(a.components))
      throw std::logic_error(fmt::format("VTK field '{}': {} values for one tuple of {}", a.name, a.values.size(),
                                         a.components));
    s += fmt::format("<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" NumberOfTuples=\"1\" "
                     "format=\"ascii\">{}</DataArray>\n",
                     xml_escaped(a.name), a.components, ascii_values(a.values));
  }
  return s + "</FieldData>\n";
}

}  // namespace

std::string vtp_text(const PolyData& d) {
  if (d.points.size() % 3 != 0) throw std::logic_error("VTK points: not a multiple of 3 coordinates");
  for (const VtkCells* c : {&d.verts, &d.lines, &d.polys}) check_cells(*c, d.point_count());
  std::string s = "<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                  "<PolyData>\n";
  s += field_data(d.field_data);
  s += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                   "NumberOfPolys=\"{}\">\n",
                   d.point_count(), d.verts.size(), d.lines.size(), d.polys.size());
  s += arrays("PointData", d.point_data, d.point_count());
  s += arrays("CellData", d.cell_data, d.cell_count());
  s += "<Points>\n" + data_array("Float64", "", 3, d.points) + "</Points>\n";
  s += cells("Verts", d.verts) + cells("Lines", d.lines) + cells("Polys", d.polys);
  return s + "</Piece>\n</PolyData>\n</VTKFile>\n";
}

std::string pvd_text(const std::vector<PvdEntry>& entries) {
  std::string s = "<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                  "<Collection>\n";
  for (const PvdEntry& e : entries)
    s += fmt::format("<DataSet timestep=\"{:.17g}\" part=\"{}\" file=\"{}\"/>\n", e.time, e.part, xml_escaped(e.file));
  return s + "</Collection>\n</VTKFile>\n";
}

}  // namespace swelldem::report
