// Tests for include/swelldem/io/table.hpp: what lab software writes is
// accepted (separators, decimal commas, metadata lines, units rows); every
// malformed file is refused with file, line and column.
#include "swelldem/io/table.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/refusal.hpp"
#include "swelldem/error.hpp"

namespace swelldem::io {
namespace {

using test::expect_refusal;

using namespace std::string_literals;

TEST(Table, ReadsBomCrlfQuotesAndBlankLines) {
  const Table t = parse_csv("\xEF\xBB\xBFtest_id, \"force_N\",note\r\n\"a,1\",0.5,\"say \"\"hi\"\"\"\r\n\r\nb,  2e-3 ,x\r\n",
                            "mem.csv");
  ASSERT_EQ(t.header.size(), 3u);
  EXPECT_EQ(t.header[0], "test_id");
  EXPECT_EQ(t.header[1], "force_N");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][0], "a,1");
  EXPECT_EQ(t.rows[0][2], "say \"hi\"");
  EXPECT_DOUBLE_EQ(t.number(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(t.number(1, 1), 2e-3);
  EXPECT_EQ(t.row_line[1], 4);  // blank line 3 skipped, line numbers kept
  EXPECT_EQ(t.delimiter, ',');
}

TEST(Table, RefusesEmptyAndHeaderOnly) {
  expect_refusal([] { parse_csv("", "e.csv"); }, {"e.csv:1", "empty"});
  expect_refusal([] { parse_csv("\n  \n;;\n", "e.csv"); }, {"e.csv:1", "empty"});
  expect_refusal([] { parse_csv("a,b\n", "h.csv"); }, {"h.csv:2", "not followed by any data row"});
  expect_refusal([] { parse_csv("", "e.csv", {}, "expected columns: a, b"); }, {"expected columns: a, b"});
}

TEST(Table, RefusesDuplicateHeaderWithColumn) {
  expect_refusal([] { parse_csv("x,force_N,x\n1,2,3\n", "d.csv"); }, {"d.csv:1:3", "duplicate", "'x'"});
}

TEST(Table, RefusesShortAndLongRowsWithLine) {
  expect_refusal([] { parse_csv("a,b,c\n1,2,3\n1,2\n", "s.csv"); }, {"s.csv:3:3", "2 cells", "3 columns", "short"});
  expect_refusal([] { parse_csv("a,b\n1,2\n1,2\n1,2,3\n", "l.csv"); }, {"l.csv:4:3", "long"});
}

TEST(Table, NumberRefusesNonNumericNanInfAndEmpty) {
  const Table t = parse_csv("a,force_N\n1,abc\n2,nan\n3,-inf\n4,\n5,1.5x\n6,1e999\n", "n.csv");
  expect_refusal([&] { t.number(0, 1); }, {"n.csv:2:2", "force_N", "not a number"});
  expect_refusal([&] { t.number(1, 1); }, {"n.csv:3:2", "NaN/inf"});
  expect_refusal([&] { t.number(2, 1); }, {"n.csv:4:2", "NaN/inf"});
  expect_refusal([&] { t.number(3, 1); }, {"n.csv:5:2", "empty cell"});
  expect_refusal([&] { t.number(4, 1); }, {"n.csv:6:2", "not a number"});
  expect_refusal([&] { t.number(5, 1); }, {"n.csv:7:2", "out of the range"});
}

// Finite but huge cells are refused where they are written, by the one
// conversion every number passes (io/number.hpp), before a solver sees them.
TEST(Table, NumberRefusesHugeAndTinyFiniteValuesWithTheirCell) {
  const Table t = parse_csv("a,force_N\n1,1e308\n2,-2e31\n3,1e-300\n4,0\n5,1e30\n", "h.csv");
  expect_refusal([&] { t.number(0, 1); }, {"h.csv:2:2", "force_N", "magnitude at most 1e+30"});
  expect_refusal([&] { t.number(1, 1); }, {"h.csv:3:2", "magnitude at most"});
  EXPECT_EQ(t.number(2, 1), 1e-300);
  EXPECT_EQ(t.number(3, 1), 0.0);
  EXPECT_EQ(t.number(4, 1), 1e30);
}

TEST(Table, MissingFileAndDirectoryAreRefused) {
  expect_refusal([] { read_csv("/nonexistent/dir/file.csv"); }, {"/nonexistent/dir/file.csv", "cannot open", "does not exist"});
  expect_refusal([] { read_csv(SWELLDEM_SOURCE_DIR "/data", {}, "compression-test CSV"); },
                 {"/data", "cannot open the compression-test CSV", "directory"});
}

// ---- separators and decimal marks ----------------------------------------

TEST(Table, DetectsSemicolonWithDecimalCommas) {
  Table t = parse_csv("Zeit;Weg;Kraft\n0;0;0\n0,5;0,001;1,25\n1;0,002;2,5E-1\n", "de.csv");
  EXPECT_EQ(t.delimiter, ';');
  ASSERT_EQ(t.header.size(), 3u);
  settle_decimal(t, {0, 1, 2});
  EXPECT_EQ(t.decimal, ',');
  EXPECT_DOUBLE_EQ(t.number(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(t.number(1, 2), 1.25);
  EXPECT_DOUBLE_EQ(t.number(2, 2), 0.25);
}

TEST(Table, DetectsTabAndPointDecimalsAfterSemicolon) {
  const Table tab = parse_csv("a\tb\n1.5\t2\n3\t4\n", "t.tsv");
  EXPECT_EQ(tab.delimiter, '\t');
  EXPECT_DOUBLE_EQ(tab.number(0, 0), 1.5);
  Table semi = parse_csv("a;b\n1.5;2\n3.25;4\n", "p.csv");
  EXPECT_EQ(semi.delimiter, ';');
  settle_decimal(semi, {0, 1});
  EXPECT_EQ(semi.decimal, '.');
  EXPECT_DOUBLE_EQ(semi.number(1, 0), 3.25);
}

TEST(Table, RefusesMixedDecimalMarksNamingBothCells) {
  Table t = parse_csv("a;b\n1,5;2\n3;4.25\n", "mix.csv");
  expect_refusal([&] { settle_decimal(t, {0, 1}); },
                 {"mix.csv:3:2", "mixed decimal marks", "'4.25'", "line 2 column 1", "'1,5'"});
}

TEST(Table, TextColumnsDoNotSettleTheDecimalMark) {
  // The test id "w4.05_01" holds a '.', the numbers decimal commas.
  Table t = parse_csv("id;w\nw4.05_01;4,05\n1.1;7,89\n", "ids.csv");
  settle_decimal(t, {1});
  EXPECT_EQ(t.decimal, ',');
  EXPECT_DOUBLE_EQ(t.number(1, 1), 7.89);
}

TEST(Table, OptionsOverrideSeparatorAndDecimal) {
  ReadOptions o;
  o.delimiter = ';';
  o.decimal = '.';
  Table t = parse_csv("a;b\n1,5;2\n", "o.csv", o);
  EXPECT_EQ(t.decimal, '.');
  expect_refusal([&] { t.number(0, 0); }, {"o.csv:2:1", "'1,5' uses a decimal comma", "--decimal"});
  ReadOptions c;
  c.decimal = ',';
  Table q = parse_csv("a,b\n\"1,5\",2\n", "q.csv", c);  // a decimal comma in a quoted cell of a ',' file
  EXPECT_DOUBLE_EQ(q.number(0, 0), 1.5);
  ReadOptions bad;
  bad.delimiter = ',';
  bad.decimal = ',';
  expect_refusal([&] { parse_csv("a,b\n1,2\n", "b.csv", bad); }, {"cannot both be ','"});
}

TEST(Table, RowSplitAtAnotherSeparatorIsRefusedWithAHint) {
  expect_refusal([] { parse_csv("a;b;c\n1;2;3\n4,5,6\n7;8;9\n", "m.csv"); },
                 {"m.csv:3", "separated by ';'", "seems to use ','"});
}

// ---- metadata lines, names and units rows --------------------------------

TEST(Table, SkipsMetadataLinesAndReadsTheUnitsRow) {
  const std::string text =
      "\"Sample\",\"w4.05_01\"\n"
      "\"Rate\",\"0.5 mm/min\"\n"
      "\n"
      "\"Time\",\"Extension\",\"Load\"\n"
      "\"(s)\",\"(mm)\",\"(N)\"\n"
      "0,0,0\n"
      "0.1,0.001,0.17\n";
  const Table t = parse_csv(text, "utm.csv");
  EXPECT_EQ(t.header_line, 4);
  EXPECT_EQ(t.header, (std::vector<std::string>{"Time", "Extension", "Load"}));
  EXPECT_EQ(t.units_line, 5);
  EXPECT_EQ(t.units, (std::vector<std::string>{"(s)", "(mm)", "(N)"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.row_line[0], 6);
}

TEST(Table, BareUnitsRowAndMetadataWithNumbers) {
  // A metadata line may hold a number ("Speed;5"); the names row is still the
  // last line without a number above the data.
  const Table t = parse_csv("Speed;5\nTime;Extension;Load\ns;mm;N\n0;0;0\n1;0,001;0,2\n", "bare.csv");
  EXPECT_EQ(t.header_line, 2);
  EXPECT_EQ(t.units_line, 3);
  EXPECT_EQ(t.units[1], "mm");
}

TEST(Table, HeaderRowOptionNamesTheLine) {
  ReadOptions o;
  o.header_row = 3;
  const Table t = parse_csv("a,b\n1,2\nc,d\n(mm),(N)\n3,4\n", "h.csv", o);
  EXPECT_EQ(t.header, (std::vector<std::string>{"c", "d"}));
  EXPECT_EQ(t.units_line, 4);
  ASSERT_EQ(t.rows.size(), 1u);
  o.header_row = 9;
  expect_refusal([&] { parse_csv("a,b\n1,2\n", "h.csv", o); }, {"h.csv:9", "--header-row"});
}

TEST(Table, RefusesATextRowInsideTheDataAndASecondHeader) {
  // Skipping lines 1-3 as metadata would lose data rows: refused.
  expect_refusal([] { parse_csv("a,b\n1,2\n3,4\nc,d\n5,6\n", "two.csv"); },
                 {"two.csv:4", "line 3 above it looks like a data row"});
  expect_refusal([] { parse_csv("a,b\n1,2\nx,y\n", "tail.csv"); }, {"tail.csv:4", "not followed by any data row"});
}

TEST(Table, RefusesAFileWithoutANamesRow) {
  expect_refusal([] { parse_csv("1,2\n3,4\n", "n.csv", {}, "expected x, y"); },
                 {"n.csv:1", "no names row", "expected x, y"});
}

TEST(Table, TrailingSeparatorsAndEmptyUnnamedColumns) {
  const Table t = parse_csv("a;b;\n1;2;\n;;;\n3;4;\n", "trail.csv");
  EXPECT_EQ(t.header.size(), 2u);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1].size(), 2u);
  expect_refusal([] { parse_csv("a;b;\n1;2;3\n", "v.csv"); }, {"v.csv:2:3", "no name"});
}

TEST(Table, UnitCells) {
  for (const char* u : {"(mm)", "[N]", "(anything)", "mm", "\xC2\xB5m", "%", "", "-", "h"}) EXPECT_TRUE(is_unit_cell(u)) << u;
  for (const char* u : {"Load", "kN", "(mm", "force_N"}) EXPECT_FALSE(is_unit_cell(u)) << u;
}

// ---- bytes that are never part of a cell ---------------------------------

TEST(Table, RefusesNulBytesWithLineAndColumnNeverTruncating) {
  expect_refusal([] { parse_csv("a,b\n1,0.5\0" "156\n"s, "nul.csv"); }, {"nul.csv:2:2", "NUL"});
  expect_refusal([] { parse_csv("a,b\0x\n1,2\n"s, "nul.csv"); }, {"nul.csv:1:2", "NUL"});
}

TEST(Table, RefusesBytesThatAreNotUtf8) {
  // latin-1 "é" in a test id, a lone continuation byte, an overlong '/', a
  // UTF-16 surrogate, a sequence cut by the end of the line.
  expect_refusal([] { parse_csv("id,b\nt\xE9st,2\n", "l1.csv"); }, {"l1.csv:2:1", "0xE9", "not valid UTF-8", "iconv"});
  expect_refusal([] { parse_csv("id,b\nt,\x80\n", "c.csv"); }, {"c.csv:2:2", "0x80"});
  expect_refusal([] { parse_csv("id,b\n\xC0\xAF,1\n", "o.csv"); }, {"o.csv:2:1", "0xC0"});
  expect_refusal([] { parse_csv("id,b\n\xED\xA0\x80,1\n", "s.csv"); }, {"s.csv:2:1", "0xED"});
  expect_refusal([] { parse_csv("id,b\n1,\xE2\x82\n", "t.csv"); }, {"t.csv:2:2", "0xE2"});
  // Valid UTF-8 is accepted as it is.
  const Table t = parse_csv("Weg [\xC2\xB5m],\xCE\x94h/h0 [%]\n1,2\n", "u.csv");
  EXPECT_EQ(t.header[0], "Weg [\xC2\xB5m]");
}

TEST(Table, RefusesControlCharactersAndLoneCarriageReturns) {
  expect_refusal([] { parse_csv("a,b\n1,0.5\r6\n", "cr.csv"); }, {"cr.csv:2:2", "carriage return"});
  expect_refusal([] { parse_csv("a,b\n1,\x01\n", "ctl.csv"); }, {"ctl.csv:2:2", "0x01"});
}

TEST(Table, RefusesAnUnclosedQuote) {
  expect_refusal([] { parse_csv("a,b\n1,\"2\n3,4\n", "q.csv"); }, {"q.csv:2:2", "quoted cell is not closed"});
}

TEST(Table, ParsesColumnMappings) {
  const auto m = parse_column_mapping("force=Kraft [N]");
  EXPECT_EQ(m.role, "force");
  EXPECT_EQ(m.header, "Kraft [N]");
  EXPECT_EQ(m.unit, "");
  const auto u = parse_column_mapping(" displacement = Weg : mm ");
  EXPECT_EQ(u.header, "Weg");
  EXPECT_EQ(u.unit, "mm");
  expect_refusal([] { parse_column_mapping("force"); }, {"ROLE=HEADER"});
  expect_refusal([] { parse_column_mapping("=Kraft"); }, {"ROLE=HEADER"});
}

}  // namespace
}  // namespace swelldem::io
