// Tests for include/swelldem/io/table.hpp: what lab software writes is
// accepted; every malformed file is refused with file, line and column.
#include "swelldem/io/table.hpp"

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace swelldem::io {
namespace {

const Quantity kForce{"force", "force", {{"force_N", 1.0}, {"force_mN", 1e-3}}, true};
const Quantity kDiameter{"diameter", "diameter", {{"diameter_um", 1e-6}, {"diameter_mm", 1e-3}}, false};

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
}

// Runs `f`, expects an InputError whose message contains every fragment.
template <class F>
void expect_refusal(F&& f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const char* frag : fragments) EXPECT_NE(what.find(frag), std::string::npos) << "'" << frag << "' not in: " << what;
  }
}

TEST(Table, RefusesEmptyAndHeaderOnly) {
  expect_refusal([] { parse_csv("", "e.csv"); }, {"e.csv:1", "empty"});
  expect_refusal([] { parse_csv("\n  \n", "e.csv"); }, {"e.csv", "empty"});
  expect_refusal([] { parse_csv("a,b\n", "h.csv"); }, {"h.csv:2", "no data rows"});
}

TEST(Table, RefusesDuplicateHeaderWithColumn) {
  expect_refusal([] { parse_csv("x,force_N,x\n1,2,3\n", "d.csv"); }, {"d.csv:1:3", "duplicate", "'x'"});
}

TEST(Table, RefusesShortAndLongRowsWithLine) {
  expect_refusal([] { parse_csv("a,b,c\n1,2,3\n1,2\n", "s.csv"); }, {"s.csv:3:3", "2 cells", "3 columns", "short"});
  expect_refusal([] { parse_csv("a,b\n1,2\n1,2\n1,2,3\n", "l.csv"); }, {"l.csv:4:3", "long"});
}

TEST(Table, NumberRefusesNonNumericNanInfAndEmpty) {
  const Table t = parse_csv("a,force_N\n1,abc\n2,nan\n3,-inf\n4,\n5,1.5x\n", "n.csv");
  expect_refusal([&] { t.number(0, 1); }, {"n.csv:2:2", "force_N", "not a number"});
  expect_refusal([&] { t.number(1, 1); }, {"n.csv:3:2", "NaN/inf"});
  expect_refusal([&] { t.number(2, 1); }, {"n.csv:4:2", "NaN/inf"});
  expect_refusal([&] { t.number(3, 1); }, {"n.csv:5:2", "empty cell"});
  expect_refusal([&] { t.number(4, 1); }, {"n.csv:6:2", "not a number"});
}

TEST(Table, MissingFileIsRefused) {
  expect_refusal([] { read_csv("/nonexistent/dir/file.csv"); }, {"/nonexistent/dir/file.csv", "cannot open"});
}

TEST(Resolve, FindsColumnAnyOrderWithUnitFactor) {
  const Table t = parse_csv("extra,force_mN,id\n1,2,3\n", "r.csv");
  const auto c = resolve(t, kForce);
  EXPECT_EQ(c.index, 1);
  EXPECT_DOUBLE_EQ(c.to_si, 1e-3);
  EXPECT_FALSE(resolve(t, kDiameter).present());
}

TEST(Resolve, RefusesMissingUnknownUnitAndTwoSpellings) {
  expect_refusal([] { resolve(parse_csv("a,b\n1,2\n", "m.csv"), kForce); },
                 {"m.csv:1", "missing", "force_N or force_mN"});
  expect_refusal([] { resolve(parse_csv("a,force_kN\n1,2\n", "u.csv"), kForce); },
                 {"u.csv:1:2", "force_kN", "unit is not known", "force_N or force_mN"});
  expect_refusal([] { resolve(parse_csv("force,a\n1,2\n", "u.csv"), kForce); }, {"u.csv:1:1", "unit is not known"});
  expect_refusal([] { resolve(parse_csv("force_N,force_mN\n1,2\n", "t.csv"), kForce); }, {"t.csv:1:2", "twice"});
  // A column merely starting with the same letters is not mistaken for it.
  EXPECT_NO_THROW(resolve(parse_csv("forceps,force_N\n1,2\n", "ok.csv"), kForce));
}

}  // namespace
}  // namespace swelldem::io
