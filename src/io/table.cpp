#include "swelldem/io/table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <fmt/format.h>
// libfccp copies file names with strncpy into fixed buffers; GCC warns about
// that inside the library's header, which is not ours to change.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"
#include <libfccp/csv.h>
#pragma GCC diagnostic pop

namespace swelldem::io {
namespace {

using quote_policy = ::io::double_quote_escape<',', '"'>;
using trim_policy = ::io::trim_chars<' ', '\t'>;

// Splits one physical line into cells with libfccp's own column chopper,
// trimming blanks and unescaping quotes the way its CSVReader does.
std::vector<std::string> split_line(char* line) {
  std::vector<std::string> cells;
  while (line != nullptr) {
    char* begin = nullptr;
    char* end = nullptr;
    ::io::detail::chop_next_column<quote_policy>(line, begin, end);
    trim_policy::trim(begin, end);
    quote_policy::unescape(begin, end);
    cells.emplace_back(begin, end);
  }
  return cells;
}

bool blank(const char* line) {
  for (; *line != '\0'; ++line)
    if (*line != ' ' && *line != '\t') return false;
  return true;
}

Table parse(::io::LineReader& reader, const std::string& name) {
  Table t;
  t.file = name;
  try {
    char* line = nullptr;
    while ((line = reader.next_line()) != nullptr && blank(line)) {
    }
    if (line == nullptr)
      throw InputError(Location{name, std::max(1L, static_cast<long>(reader.get_file_line())), 0, ""},
                       "the file is empty: expected a header line");
    t.header_line = static_cast<long>(reader.get_file_line());
    const long header_line = t.header_line;
    t.header = split_line(line);
    std::set<std::string> seen;
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      const Location where{name, header_line, static_cast<long>(c + 1), t.header[c]};
      if (t.header[c].empty()) throw InputError(where, "empty column name in the header");
      if (!seen.insert(t.header[c]).second)
        throw InputError(where, fmt::format("duplicate column name '{}' in the header", t.header[c]));
    }
    while ((line = reader.next_line()) != nullptr) {
      if (blank(line)) continue;
      const long ln = static_cast<long>(reader.get_file_line());
      auto cells = split_line(line);
      if (cells.size() != t.header.size()) {
        const long col = static_cast<long>(std::min(cells.size(), t.header.size()) + 1);
        throw InputError(Location{name, ln, col, ""},
                         fmt::format("row has {} cells but the header has {} columns ({} row)", cells.size(),
                                     t.header.size(), cells.size() < t.header.size() ? "short" : "long"));
      }
      t.rows.push_back(std::move(cells));
      t.row_line.push_back(ln);
    }
  } catch (const ::io::error::base& e) {
    // libfccp's own errors: unbalanced quotes, over-long lines.
    throw InputError(Location{name, static_cast<long>(reader.get_file_line()), 0, ""},
                     fmt::format("malformed CSV: {}", e.what()));
  }
  if (t.rows.empty())
    throw InputError(Location{name, t.header_line + 1, 0, ""}, "the file has a header but no data rows");
  return t;
}

}  // namespace

int Table::column(std::string_view n) const {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == n) return static_cast<int>(c);
  return -1;
}

Location Table::at(std::size_t row, int col) const {
  return Location{file, row < row_line.size() ? row_line[row] : 0, col + 1L,
                  col >= 0 && static_cast<std::size_t>(col) < header.size() ? header[static_cast<std::size_t>(col)] : ""};
}

double Table::number(std::size_t row, int col) const {
  const std::string& s = rows.at(row).at(static_cast<std::size_t>(col));
  if (s.empty()) throw InputError(at(row, col), "empty cell: expected a number");
  double v = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range)
    throw InputError(at(row, col), fmt::format("'{}' is out of the range of a double", s));
  if (ec != std::errc() || ptr != last)
    throw InputError(at(row, col), fmt::format("'{}' is not a number", s));
  if (!std::isfinite(v)) throw InputError(at(row, col), fmt::format("'{}' is not a finite number (NaN/inf)", s));
  return v;
}

Table read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(Location{path, 0, 0, ""}, "cannot open the file for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  return parse_csv(buf.str(), path);
}

Table parse_csv(std::string_view text, const std::string& name) {
  ::io::LineReader reader(name.c_str(), text.data(), text.data() + text.size());
  return parse(reader, name);
}

std::string accepted_names(const Quantity& q) {
  std::string s;
  for (std::size_t i = 0; i < q.accepted.size(); ++i) {
    if (i > 0) s += (i + 1 == q.accepted.size()) ? " or " : ", ";
    s += q.accepted[i].name;
  }
  return s;
}

ResolvedColumn resolve(const Table& t, const Quantity& q) {
  ResolvedColumn found;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    const Location where{t.file, t.header_line, static_cast<long>(c + 1), h};
    bool known = false;
    for (const auto& u : q.accepted) {
      if (h != u.name) continue;
      known = true;
      if (found.present())
        throw InputError(where, fmt::format("{} is given twice, as '{}' and '{}': keep one column", q.what,
                                            found.name, h));
      found = {static_cast<int>(c), u.to_si, h};
    }
    const bool has_stem = !q.stem.empty() && h.compare(0, q.stem.size(), q.stem) == 0 &&
                          (h.size() == q.stem.size() || h[q.stem.size()] == '_');
    if (!known && has_stem)
      throw InputError(where, fmt::format("column '{}' looks like {} but its unit is not known; accepted names: {}", h,
                                          q.what, accepted_names(q)));
  }
  if (!found.present() && q.required)
    throw InputError(Location{t.file, t.header_line, 0, ""},
                     fmt::format("required column for {} is missing; accepted names: {}", q.what, accepted_names(q)));
  return found;
}

}  // namespace swelldem::io
