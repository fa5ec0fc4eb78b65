// io/table.hpp — the one strict CSV layer of swelldem: lab files as they come.
//
// Every lab file goes through here. A testing machine or a spreadsheet writes
// a few metadata lines, a names row ("Time","Extension","Load"), often a units
// row below it ("(s)","(mm)","(N)"), then the numbers; it separates cells with
// `,`, `;` or a tab, and with `;` or a tab often writes decimal commas. This
// layer finds all of that without being told, and lets the user say it when
// the file is ambiguous (ReadOptions). What the columns mean is not decided
// here (io/columns.hpp does that); cells stay text until a caller asks for a
// number.
//
// How a file is read, in order:
//  1. A UTF-8 byte-order mark is skipped; lines end in LF or CRLF.
//  2. Separator: the one of tab, `;`, `,` that splits the most lines at the
//     end of the file into the same number (≥ 2) of cells; ties go to tab,
//     then `;`, then `,`. Quotes are honoured (libfccp's column chopper).
//  3. Bytes: a NUL, any other control character but tab, or bytes that are not
//     valid UTF-8 are refused with line and column, never truncated or passed
//     on (no JSON writer downstream can fail on them). The file is not
//     transcoded: a latin-1 or Windows-1252 file is refused with a hint.
//  4. Lines that are blank or hold only empty cells are skipped.
//  5. Names row: the last line without a number above the numeric block at the
//     end of the file; when that line is a units row (every non-empty cell is
//     `(unit)`, `[unit]` or a known unit), the names row is the line above it.
//     Lines above the names row are metadata and are skipped, but one that
//     looks like a data row (same cells, numbers where the first data row has
//     them) is refused: data would be lost. `header_row` names the line.
//  6. Every line below is a data row with exactly the header's cell count.
//
// Every refusal is an InputError that names the file, the line and, where it
// applies, the column.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "swelldem/error.hpp"

namespace swelldem::io {

// `--column ROLE=HEADER[:unit]`: the column named HEADER has role ROLE, in `unit`
// when given (else the unit comes from the header or the units row).
struct ColumnMapping {
  std::string role;
  std::string header;
  std::string unit;  // empty: from the file
};

// How to read a lab file; the defaults detect everything.
struct ReadOptions {
  char delimiter = 0;   // ',', ';' or '\t'; 0: detected
  char decimal = 0;     // '.' or ','; 0: '.' with `,` separators, either (not mixed) otherwise
  long header_row = 0;  // physical line (1-based) of the names row; 0: found
  std::vector<ColumnMapping> columns;
};

// Parses "ROLE=HEADER" or "ROLE=HEADER:unit" (the unit after the last ':').
// Throws InputError on a missing '=' or an empty role or header.
ColumnMapping parse_column_mapping(const std::string& spec);

struct Table {
  std::string file;
  char delimiter = ',';
  char decimal = 0;                            // '.' or ','; 0: not settled yet (see settle_decimal)
  std::string decimal_reason;                  // what settled it, for messages ("line 5 column 2 ('0,3')")
  std::vector<std::string> header;             // trimmed, unquoted names row
  std::vector<std::string> units;              // units row, same size as header; empty when there is none
  long header_line = 1;                        // physical line of the names row
  long units_line = 0;                         // physical line of the units row; 0: none
  std::vector<std::vector<std::string>> rows;  // rows[i].size() == header.size()
  std::vector<long> row_line;                  // physical line of each row (1-based)

  // Index of a column by exact name, or -1.
  int column(std::string_view name) const;
  // Location of a cell (row index, column index), for error messages.
  Location at(std::size_t row, int col) const;
  // The cell as a finite number with the table's decimal mark; refuses empty,
  // non-numeric, NaN and inf cells, and a decimal mark other than the file's,
  // with file, line and column.
  double number(std::size_t row, int col) const;
};

// Reads a lab CSV file (after io::require_regular_file) and splits it as above.
// `what` names the file in messages ("compression-test CSV").
Table read_csv(const std::string& path, const ReadOptions& options = {}, std::string_view what = "CSV file");
// The same for text in memory; `name` is used in messages. `expected` is added
// to the refusals of a file without a names row or data ("expected columns: ...").
Table parse_csv(std::string_view text, const std::string& name, const ReadOptions& options = {},
                std::string_view expected = "");

// Fixes the table's decimal mark from the numeric columns `columns` (file
// order, row by row) when neither an option nor the separator fixed it, and
// refuses a file whose numbers mix decimal points and decimal commas, naming
// both cells. Columns that hold text (test ids) are left out so "w4.05_01"
// cannot decide anything.
void settle_decimal(Table& table, std::vector<int> columns);

// True for a cell a units row may hold: "(mm)", "[N]", a known unit ("mm", see
// io/units.hpp) or nothing.
bool is_unit_cell(std::string_view cell);

}  // namespace swelldem::io
