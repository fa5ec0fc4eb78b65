#include "swelldem/io/table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include <fmt/format.h>
// libfccp copies file names with strncpy into fixed buffers; GCC warns about
// that inside the library's header, which is not ours to change.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-truncation"
#endif
#include <libfccp/csv.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include "swelldem/io/input_file.hpp"
#include "swelldem/io/number.hpp"
#include "swelldem/io/units.hpp"

namespace swelldem::io {
namespace {

constexpr char kSeparators[] = {'\t', ';', ','};  // detection order: the first wins a tie

struct RawLine {
  long number;  // physical, 1-based
  std::string_view text;
};

struct CellLine {
  long number;
  std::vector<std::string> cells;
};

std::string separator_name(char d) { return d == '\t' ? "tab" : fmt::format("'{}'", d); }

// Stage 1: physical lines, without a UTF-8 byte-order mark and line ends (LF or CRLF).
std::vector<RawLine> split_lines(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<RawLine> lines;
  long n = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({++n, line});
    pos = end + 1;
  }
  return lines;
}

// 1-based cell of the byte at `offset`: separators outside quotes before it, plus one.
long cell_at(std::string_view line, std::size_t offset, char sep) {
  long cell = 1;
  bool quoted = false;
  for (std::size_t i = 0; i < offset && i < line.size(); ++i) {
    if (line[i] == '"') quoted = !quoted;
    else if (line[i] == sep && !quoted) ++cell;
  }
  return cell;
}

long cell_count(std::string_view line, char sep) { return cell_at(line, line.size(), sep); }

bool only_separators(std::string_view line) { return line.find_first_not_of(" \t,;") == std::string_view::npos; }

// Stage 2: the separator that splits the most trailing lines into one count (≥ 2) of cells.
char detect_separator(const std::vector<RawLine>& lines) {
  std::vector<std::string_view> tail;
  for (auto it = lines.rbegin(); it != lines.rend(); ++it)
    if (!only_separators(it->text)) tail.push_back(it->text);
  char best = ',';
  std::size_t best_run = 0;
  for (char sep : kSeparators) {
    if (tail.empty()) break;
    const long n = cell_count(tail[0], sep);
    if (n < 2) continue;
    std::size_t run = 1;
    while (run < tail.size() && cell_count(tail[run], sep) == n) ++run;
    if (run > best_run) best = sep, best_run = run;
  }
  return best;
}

// Length of the valid UTF-8 sequence at s[i] (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF), or 0.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  auto byte = [&](std::size_t k) { return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u; };
  auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) { return byte(k) >= lo && byte(k) <= hi; };
  const unsigned c = byte(0);
  if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
  if (c == 0xE0) return cont(1, 0xA0) && cont(2) ? 3 : 0;
  if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) return cont(1) && cont(2) ? 3 : 0;
  if (c == 0xED) return cont(1, 0x80, 0x9F) && cont(2) ? 3 : 0;
  if (c == 0xF0) return cont(1, 0x90) && cont(2) && cont(3) ? 4 : 0;
  if (c >= 0xF1 && c <= 0xF3) return cont(1) && cont(2) && cont(3) ? 4 : 0;
  if (c == 0xF4) return cont(1, 0x80, 0x8F) && cont(2) && cont(3) ? 4 : 0;
  return 0;
}

std::string byte_problem(unsigned char c) {
  if (c == 0) return "a NUL byte (0x00) cannot be part of a CSV file (is it UTF-16, or binary?): save it as UTF-8 text";
  if (c == '\r') return "a carriage return (0x0D) inside a line: lines must end in LF or CRLF";
  if (c < 0x20 || c == 0x7F) return fmt::format("control character 0x{:02X} is not allowed in a CSV file", c);
  return fmt::format("byte 0x{:02X} is not valid UTF-8: the file must be UTF-8 text (a latin-1 or Windows-1252 "
                     "file converts with `iconv -f WINDOWS-1252 -t UTF-8`)",
                     c);
}

// Stage 3: no NUL, no control character but tab, nothing that is not UTF-8.
void check_bytes(const RawLine& line, char sep, const std::string& name) {
  const std::string_view s = line.text;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 1;
    const bool ok = c < 0x80 ? (c >= 0x20 || c == '\t') && c != 0x7F : (n = utf8_length(s, i)) > 0;
    if (!ok) throw InputError(Location{name, line.number, cell_at(s, i, sep), ""}, byte_problem(c));
    i += n;
  }
}

template <char Sep>
std::vector<std::string> chop(std::string& buffer) {
  using quote_policy = ::io::double_quote_escape<Sep, '"'>;
  using trim_policy = ::io::trim_chars<' ', '\t'>;
  std::vector<std::string> cells;
  char* rest = buffer.data();
  while (rest != nullptr) {
    char* begin = nullptr;
    char* end = nullptr;
    ::io::detail::chop_next_column<quote_policy>(rest, begin, end);
    trim_policy::trim(begin, end);
    quote_policy::unescape(begin, end);
    cells.emplace_back(begin, end);
  }
  return cells;
}

// Stage 2b: one line into trimmed, unquoted cells (libfccp's column chopper).
std::vector<std::string> split_cells(const RawLine& line, char sep, const std::string& name) {
  std::string buffer(line.text);
  try {
    return sep == ';' ? chop<';'>(buffer) : sep == '\t' ? chop<'\t'>(buffer) : chop<','>(buffer);
  } catch (const ::io::error::base&) {
    const std::size_t quote = line.text.rfind('"');
    throw InputError(Location{name, line.number, cell_at(line.text, quote, sep), ""},
                     "a quoted cell is not closed: quotes come in pairs, and a quote inside a quoted cell is "
                     "written twice (\"\")");
  }
}

// Stage 4: lines with at least one non-empty cell (a line of separators and blanks is blank).
std::vector<CellLine> split_all(const std::vector<RawLine>& raw, char sep, const std::string& name) {
  std::vector<CellLine> lines;
  for (const RawLine& l : raw) {
    if (only_separators(l.text)) continue;
    auto cells = split_cells(l, sep, name);
    if (std::all_of(cells.begin(), cells.end(), [](const std::string& c) { return c.empty(); })) continue;
    lines.push_back({l.number, std::move(cells)});
  }
  return lines;
}

// from_chars over the whole cell (an optional leading '+'), with `mark` as the decimal mark.
bool parse_number(std::string_view s, char mark, double& v, std::errc* error = nullptr) {
  std::string t(s.substr(!s.empty() && s.front() == '+' ? 1 : 0));
  if (t.empty()) return false;
  if (mark == ',') {
    if (t.find('.') != std::string::npos) return false;
    std::replace(t.begin(), t.end(), ',', '.');
  }
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (error != nullptr) *error = ec;
  return ptr == t.data() + t.size() && (ec == std::errc() || ec == std::errc::result_out_of_range);
}

struct Marks {
  bool point, comma;  // decimal marks a number may use while the header is looked for
};

Marks marks_for(const ReadOptions& o, char sep) {
  if (o.decimal != 0) return {o.decimal == '.', o.decimal == ','};
  return {true, sep != ','};
}

bool looks_numeric(std::string_view cell, Marks m) {
  double v = 0.0;
  return (m.point && parse_number(cell, '.', v)) || (m.comma && parse_number(cell, ',', v));
}

bool has_number(const CellLine& l, Marks m) {
  return std::any_of(l.cells.begin(), l.cells.end(), [&](const std::string& c) { return looks_numeric(c, m); });
}

bool is_units_row(const CellLine& l) {
  bool any = false;
  for (const auto& c : l.cells) {
    if (!is_unit_cell(c)) return false;
    any = any || !c.empty();
  }
  return any;
}

struct Place {
  std::size_t names = 0;
  bool has_units = false;
  std::size_t first_data = 0;
};

std::string with_expected(std::string message, std::string_view expected) {
  if (!expected.empty()) message += fmt::format("; {}", expected);
  return message;
}

// " (this line seems to use ',' where the file uses ';')" when splitting the
// line at another separator gives `n` cells.
std::string separator_hint(std::string_view text, std::size_t n, char sep) {
  for (char other : kSeparators)
    if (other != sep && cell_count(text, other) == static_cast<long>(n))
      return fmt::format(" (this file's cells are separated by {}, but this line seems to use {})", separator_name(sep),
                         separator_name(other));
  return "";
}

// The same hint for a line that the file's separator leaves whole.
std::string unsplit_hint(std::string_view text, char sep) {
  if (cell_count(text, sep) != 1) return "";
  for (char other : kSeparators)
    if (other != sep && cell_count(text, other) >= 2) return separator_hint(text, cell_count(text, other), sep);
  return "";
}

// A line above the names row that has the first data row's cells, with numbers
// where it has them, would be data silently lost.
void refuse_data_above(const std::vector<CellLine>& lines, const Place& p, Marks m, char sep,
                       const std::vector<RawLine>& raw, const std::string& name) {
  const auto& first = lines[p.first_data].cells;
  for (std::size_t i = p.names; i-- > 0;) {
    const auto& c = lines[i].cells;
    if (c.size() != first.size() || !has_number(lines[i], m)) continue;
    bool same = true;
    for (std::size_t j = 0; j < c.size() && j < first.size() && same; ++j)
      same = !looks_numeric(first[j], m) || looks_numeric(c[j], m);
    if (!same) continue;
    throw InputError(Location{name, lines[p.names].number, 0, ""},
                     fmt::format("this line has no number, so it would be the names row, but line {} above it looks "
                                 "like a data row (a row of text inside the data, or a second names row?); the names "
                                 "row must come before every data row (--header-row N names it){}",
                                 lines[i].number,
                                 separator_hint(raw[static_cast<std::size_t>(lines[p.names].number - 1)].text,
                                                first.size(), sep)));
  }
}

// Stage 5: where the names row, the units row and the data are.
Place find_header(const std::vector<CellLine>& lines, const ReadOptions& o, Marks m, char sep,
                  const std::vector<RawLine>& raw, const std::string& name, std::string_view expected) {
  Place p;
  if (o.header_row > 0) {
    const auto it = std::find_if(lines.begin(), lines.end(), [&](const CellLine& l) { return l.number >= o.header_row; });
    if (it == lines.end() || it->number != o.header_row)
      throw InputError(Location{name, o.header_row, 0, ""},
                       "--header-row: this line is blank or past the end of the file; it should hold the names row");
    p.names = static_cast<std::size_t>(it - lines.begin());
    p.has_units = p.names + 1 < lines.size() && is_units_row(lines[p.names + 1]);
  } else {
    std::size_t k = lines.size();
    while (k > 0 && has_number(lines[k - 1], m)) --k;
    if (k == 0)
      throw InputError(Location{name, lines.front().number, 0, ""},
                       with_expected("no names row: every line holds a number, but the columns must be named in a "
                                     "row above the numbers",
                                     expected));
    p.names = k - 1;
    if (is_units_row(lines[p.names]) && p.names > 0 && !has_number(lines[p.names - 1], m)) {
      p.has_units = true;
      --p.names;
    }
  }
  p.first_data = p.names + (p.has_units ? 2 : 1);
  if (p.first_data >= lines.size())
    throw InputError(Location{name, lines[p.first_data - 1].number + 1, 0, ""},
                     fmt::format("the names row (line {}) is not followed by any data row: expected one row per "
                                 "sample point{}",
                                 lines[p.names].number,
                                 unsplit_hint(raw[static_cast<std::size_t>(lines[p.names].number - 1)].text, sep)));
  if (o.header_row == 0) refuse_data_above(lines, p, m, sep, raw, name);
  return p;
}

// Stage 6: every data row has the names row's cell count.
void check_row_size(const CellLine& l, std::size_t n, char sep, const std::vector<RawLine>& raw,
                    const std::string& name) {
  if (l.cells.size() == n) return;
  const std::string hint = separator_hint(raw[static_cast<std::size_t>(l.number - 1)].text, n, sep);
  throw InputError(Location{name, l.number, static_cast<long>(std::min(l.cells.size(), n) + 1), ""},
                   fmt::format("row has {} cells but the header has {} columns ({} row){}", l.cells.size(), n,
                               l.cells.size() < n ? "short" : "long", hint));
}

void check_names(const Table& t) {
  std::set<std::string> seen;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    if (t.header[c].empty()) continue;
    if (!seen.insert(t.header[c]).second)
      throw InputError(Location{t.file, t.header_line, static_cast<long>(c + 1), t.header[c]},
                       fmt::format("duplicate column name '{}' in the header", t.header[c]));
  }
}

// A column without a name is accepted only when it is empty throughout (a
// trailing separator); it is dropped.
void drop_unnamed_columns(Table& t) {
  for (std::size_t c = t.header.size(); c-- > 0;) {
    if (!t.header[c].empty()) continue;
    if (!t.units.empty() && !t.units[c].empty())
      throw InputError(Location{t.file, t.units_line, static_cast<long>(c + 1), ""},
                       "a unit for a column that has no name in the names row");
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      if (!t.rows[r][c].empty())
        throw InputError(Location{t.file, t.row_line[r], static_cast<long>(c + 1), ""},
                         fmt::format("a value in column {}, which has no name in the names row (line {})", c + 1,
                                     t.header_line));
    t.header.erase(t.header.begin() + static_cast<std::ptrdiff_t>(c));
    if (!t.units.empty()) t.units.erase(t.units.begin() + static_cast<std::ptrdiff_t>(c));
    for (auto& row : t.rows) row.erase(row.begin() + static_cast<std::ptrdiff_t>(c));
  }
  if (t.header.empty())
    throw InputError(Location{t.file, t.header_line, 0, ""}, "the names row names no column");
}

void set_units(Table& t, const CellLine& units) {
  t.units_line = units.number;
  t.units = units.cells;
  for (std::size_t c = t.header.size(); c < t.units.size(); ++c)
    if (!t.units[c].empty())
      throw InputError(Location{t.file, t.units_line, static_cast<long>(c + 1), ""},
                       fmt::format("the units row has more cells than the names row (line {})", t.header_line));
  t.units.resize(t.header.size());
}

Table build_table(std::vector<CellLine>& lines, const Place& p, char sep, const ReadOptions& o,
                  const std::vector<RawLine>& raw, const std::string& name) {
  Table t;
  t.file = name;
  t.delimiter = sep;
  if (o.decimal != 0) {
    t.decimal = o.decimal;
    t.decimal_reason = "the reading options (--decimal)";
  } else if (sep == ',') {
    t.decimal = '.';
    t.decimal_reason = "the ',' separator";
  }
  t.header_line = lines[p.names].number;
  t.header = std::move(lines[p.names].cells);
  check_names(t);
  if (p.has_units) set_units(t, lines[p.names + 1]);
  for (std::size_t i = p.first_data; i < lines.size(); ++i) {
    check_row_size(lines[i], t.header.size(), sep, raw, name);
    t.rows.push_back(std::move(lines[i].cells));
    t.row_line.push_back(lines[i].number);
  }
  drop_unnamed_columns(t);
  return t;
}

}  // namespace

ColumnMapping parse_column_mapping(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos)
    throw InputError(fmt::format("--column '{}': expected ROLE=HEADER or ROLE=HEADER:unit", spec));
  ColumnMapping m;
  auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  m.role = trim(spec.substr(0, eq));
  std::string rest = spec.substr(eq + 1);
  if (const auto colon = rest.rfind(':'); colon != std::string::npos) {
    m.unit = trim(rest.substr(colon + 1));
    rest = rest.substr(0, colon);
  }
  m.header = trim(rest);
  if (m.role.empty() || m.header.empty())
    throw InputError(fmt::format("--column '{}': expected ROLE=HEADER or ROLE=HEADER:unit", spec));
  return m;
}

bool is_unit_cell(std::string_view c) {
  if (c.empty()) return true;
  if (c.size() >= 2 && ((c.front() == '(' && c.back() == ')') || (c.front() == '[' && c.back() == ']'))) return true;
  return is_known_unit(c);
}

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
  const char mark = decimal == ',' ? ',' : '.';
  const char other = mark == ',' ? '.' : ',';
  double v = 0.0;
  std::errc ec{};
  if (!parse_number(s, mark, v, &ec)) {
    if (s.find(other) != std::string::npos && parse_number(s, other, v))
      throw InputError(at(row, col),
                       fmt::format("'{}' uses a decimal {}, but this file's decimal mark is '{}' (set by {}); one file "
                                   "uses one decimal mark",
                                   s, other == ',' ? "comma" : "point", mark,
                                   decimal_reason.empty() ? "default" : decimal_reason));
    throw InputError(at(row, col), fmt::format("'{}' is not a number", s));
  }
  if (ec == std::errc::result_out_of_range)
    throw InputError(at(row, col), fmt::format("'{}' is out of the range of a double", s));
  if (!std::isfinite(v)) throw InputError(at(row, col), fmt::format("'{}' is not a finite number (NaN/inf)", s));
  if (const auto why = real_problem(v)) throw InputError(at(row, col), fmt::format("'{}': {}", s, *why));
  return v;
}

void settle_decimal(Table& t, std::vector<int> columns) {
  if (t.decimal != 0) return;
  std::sort(columns.begin(), columns.end());  // file order within a row
  Location first;
  char first_mark = 0;
  std::string first_cell;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (int c : columns) {
      const std::string& s = t.rows[r][static_cast<std::size_t>(c)];
      double v = 0.0;
      const char mark = s.find(',') != std::string::npos && parse_number(s, ',', v)   ? ','
                        : s.find('.') != std::string::npos && parse_number(s, '.', v) ? '.'
                                                                                       : 0;
      if (mark == 0) continue;
      if (first_mark == 0) {
        first_mark = mark;
        first = t.at(r, c);
        first_cell = s;
      } else if (mark != first_mark) {
        throw InputError(t.at(r, c), fmt::format("mixed decimal marks: '{}' uses a decimal {}, but line {} column {} "
                                                 "('{}') uses a decimal {}; one file uses one decimal mark",
                                                 s, mark == ',' ? "comma" : "point", first.line, first.column,
                                                 first_cell, first_mark == ',' ? "comma" : "point"));
      }
    }
  t.decimal = first_mark == 0 ? '.' : first_mark;
  t.decimal_reason = first_mark == 0 ? "no number with a decimal mark"
                                     : fmt::format("line {} column {} ('{}')", first.line, first.column, first_cell);
}

Table parse_csv(std::string_view text, const std::string& name, const ReadOptions& options, std::string_view expected) {
  if (options.delimiter != 0 && options.delimiter != ',' && options.delimiter != ';' && options.delimiter != '\t')
    throw InputError(fmt::format("the separator must be ',', ';' or a tab (got '{}')", options.delimiter));
  if (options.decimal != 0 && options.decimal != '.' && options.decimal != ',')
    throw InputError(fmt::format("the decimal mark must be '.' or ',' (got '{}')", options.decimal));
  const std::vector<RawLine> raw = split_lines(text);
  if (options.decimal != 0 && options.decimal == options.delimiter)
    throw InputError(fmt::format("the decimal mark and the separator cannot both be '{}'", options.delimiter));
  const char sep = options.delimiter != 0 ? options.delimiter : detect_separator(raw);
  for (const RawLine& l : raw) check_bytes(l, sep, name);
  std::vector<CellLine> lines = split_all(raw, sep, name);
  if (lines.empty()) throw InputError(Location{name, 1, 0, ""}, with_expected("the file is empty", expected));
  const Place place = find_header(lines, options, marks_for(options, sep), sep, raw, name, expected);
  return build_table(lines, place, sep, options, raw, name);
}

Table read_csv(const std::string& path, const ReadOptions& options, std::string_view what) {
  return parse_csv(read_input_file(path, what), path, options);
}

}  // namespace swelldem::io
