// io/table.hpp — the one strict CSV layer of swelldem.
//
// Every lab file goes through here. Splitting is done by fast-cpp-csv-parser
// (libfccp: UTF-8 BOM, CRLF, quoted fields); this layer adds what a scientific
// reader needs on top: a header whose names carry the unit (`force_mN`), a
// conversion factor to SI chosen once from that name, and refusals that point
// at file, line and column. Cells stay text until a caller asks for a number,
// so one parser serves every file kind (compression tests, measured and
// predicted oedometer curves).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "swelldem/error.hpp"

namespace swelldem::io {

struct Table {
  std::string file;
  std::vector<std::string> header;             // trimmed, unquoted column names
  std::vector<std::vector<std::string>> rows;  // rows[i].size() == header.size()
  std::vector<long> row_line;                  // physical line of each row (1-based)
  long header_line = 1;                        // physical line of the header

  // Index of a column by exact name, or -1.
  int column(std::string_view name) const;
  // Location of a cell (row index, column index), for error messages.
  Location at(std::size_t row, int col) const;
  // The cell as a finite number; refuses empty, non-numeric, NaN and inf
  // cells with file, line and column.
  double number(std::size_t row, int col) const;
};

// Reads and splits a CSV file with a header line. Refuses a missing or empty
// file, a header without data rows, duplicate or empty header names, and rows
// with fewer or more cells than the header. Blank lines are skipped.
Table read_csv(const std::string& path);
// The same for text already in memory; `name` is used in messages.
Table parse_csv(std::string_view text, const std::string& name);

// One accepted spelling of a quantity: the column name and the factor that
// converts its values to SI (displacement_um -> 1e-6).
struct UnitColumn {
  std::string name;
  double to_si;
};

// A physical quantity a reader wants, with every accepted column name. `stem`
// is the unit-less prefix ("force"): a header that starts with it but is not
// accepted ("force_kN", "force") is refused instead of silently ignored.
struct Quantity {
  std::string what;  // human name, for messages: "force"
  std::string stem;
  std::vector<UnitColumn> accepted;
  bool required = true;
};

struct ResolvedColumn {
  int index = -1;  // -1: optional quantity not present
  double to_si = 1.0;
  std::string name;
  bool present() const { return index >= 0; }
};

// Finds the column of `q` in the table. Refuses: a required quantity missing,
// two spellings of one quantity at once, a column with the quantity's stem but
// an unknown unit. Messages list the accepted names.
ResolvedColumn resolve(const Table& table, const Quantity& q);

// "a, b or c"
std::string accepted_names(const Quantity& q);

}  // namespace swelldem::io
