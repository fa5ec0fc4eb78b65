// Tests for include/swelldem/io/columns.hpp: a lab's headers (name_unit,
// Name (unit), Name [unit], a units row, synonyms, --column mappings) find
// their roles and units; nothing is guessed.
#include "swelldem/io/columns.hpp"

#include <gtest/gtest.h>

#include "support/refusal.hpp"
#include "swelldem/error.hpp"

namespace swelldem::io {
namespace {

using test::expect_refusal;

const Role kForce{"force", "force", {"force", "load"}, kForceUnits, std::nullopt, true, false};
const Role kDisp{"displacement", "displacement", {"displacement", "extension", "position"}, kLengthUnits,
                 std::nullopt, true, false};
const Role kX{"x", "water content x", {"x"}, kFractionUnits, 1.0, false, true};
const Role kId{"test_id", "test id", {"test_id", "sample"}, {}, std::nullopt, false, false};

std::vector<ResolvedColumn> resolve(const std::string& text, const std::vector<Role>& roles,
                                    const std::vector<ColumnMapping>& m = {}) {
  Table t = parse_csv(text, "c.csv");
  return resolve_columns(t, roles, m);
}

TEST(Columns, TheThreeWaysOfWritingAUnit) {
  for (const char* header : {"extra,force_mN\n1,2\n", "extra,Load (mN)\n1,2\n", "extra, LOAD [mN] \n1,2\n",
                             "extra,Force\n,(mN)\n1,2\n", "extra,load\n,mN\n1,2\n"}) {
    const auto c = resolve(header, {kForce});
    EXPECT_EQ(c[0].index, 1) << header;
    EXPECT_DOUBLE_EQ(c[0].to_si, 1e-3) << header;
    EXPECT_EQ(c[0].unit, "mN") << header;
  }
  const auto um = resolve("Extension [\xC2\xB5m]\n1\n", {kDisp});
  EXPECT_DOUBLE_EQ(um[0].to_si, 1e-6);
  EXPECT_EQ(um[0].unit, "um");
}

TEST(Columns, OptionalAndUnitlessRoles) {
  const auto c = resolve("x,force_N,sample\n0.1,2,a\n", {kX, kForce, kId});
  EXPECT_EQ(c[0].index, 0);
  EXPECT_DOUBLE_EQ(c[0].to_si, 1.0);
  EXPECT_EQ(c[2].index, 2);
  EXPECT_FALSE(resolve("force_N\n2\n", {kForce, kX})[1].present());
}

TEST(Columns, RefusesAMissingRoleListingTheNamesRow) {
  expect_refusal([] { resolve("meta,1\nTime (s),Weg\n0,1\n", {kForce}); },
                 {"c.csv:2", "no column for the force", "force or load", "--column force=", "'Time (s)', 'Weg'"});
}

TEST(Columns, RefusesUnknownAndMissingUnitsWhereTheyAreWritten) {
  expect_refusal([] { resolve("a,force_kN\n1,2\n", {kForce}); }, {"c.csv:1:2", "'kN'", "N or mN"});
  expect_refusal([] { resolve("a,Load [kN]\n1,2\n", {kForce}); }, {"c.csv:1:2", "'kN'"});
  expect_refusal([] { resolve("Time,Load\n(s),(lbf)\n1,2\n", {kForce}); }, {"c.csv:2:2", "'lbf'", "not known"});
  expect_refusal([] { resolve("force,a\n1,2\n", {kForce}); }, {"c.csv:1:1", "has no unit"});
  expect_refusal([] { resolve("Load (N)\n(mN)\n1\n", {kForce}); }, {"c.csv:2:1", "units row says 'mN'"});
  // A column merely starting with the same letters is not mistaken for it.
  EXPECT_EQ(resolve("forceps,force_N\n1,2\n", {kForce})[0].index, 1);
  // A text role takes no unit.
  expect_refusal([] { resolve("sample (mm),force_N\n1,2\n", {kId, kForce}); }, {"c.csv:1:1", "takes no unit"});
}

TEST(Columns, LooseRolesIgnoreWhatTheyDoNotAccept) {
  const auto c = resolve("x_axis,x (%),x,force_N\n1,2,0.1,3\n", {kX, kForce});
  EXPECT_EQ(c[0].index, 2);
}

TEST(Columns, RefusesTwoColumnsThatCouldBeOneRoleNamingBoth) {
  expect_refusal([] { resolve("Time,Load (N),Force (N)\n1,2,3\n", {kForce}); },
                 {"c.csv:1:3", "two columns could be the force", "'Load (N)' (column 2)", "'Force (N)' (column 3)",
                  "--column force="});
  expect_refusal([] { resolve("force_N,force_mN\n1,2\n", {kForce}); }, {"c.csv:1:2", "could be the force"});
}

TEST(Columns, MappingsChooseAColumnAndItsUnit) {
  // By the name without its unit, by the whole cell, with a unit of its own.
  const std::string text = "Zeit [s];Weg [mm];Kraft;Load (N)\n0;0;0;0\n1;0,001;0,2;0,2\n";
  const auto a = resolve(text, {kDisp, kForce}, {{"displacement", "weg", ""}, {"force", "Kraft", "N"}});
  EXPECT_EQ(a[0].index, 1);
  EXPECT_DOUBLE_EQ(a[0].to_si, 1e-3);
  EXPECT_EQ(a[1].index, 2);  // the mapped column wins: 'Load (N)' is not looked at
  EXPECT_EQ(a[1].unit, "N");
  const auto b = resolve(text, {kForce}, {{"force", "Load (N)", ""}});
  EXPECT_EQ(b[0].index, 3);
  // Mappings for roles of another file are left alone.
  EXPECT_EQ(resolve("force_N\n1\n", {kForce}, {{"test_id", "Probe", ""}})[0].index, 0);
}

TEST(Columns, RefusesMappingsThatDoNotFit) {
  const std::string text = "Weg [mm],Weg [um],Kraft [N]\n1,2,3\n";
  expect_refusal([&] { resolve(text, {kForce}, {{"force", "Last", ""}}); },
                 {"c.csv:1", "--column force=Last", "no column named 'Last'", "'Kraft [N]'"});
  expect_refusal([&] { resolve(text, {kDisp}, {{"displacement", "Weg", ""}}); }, {"two columns are named so"});
  expect_refusal([&] { resolve(text, {kForce}, {{"force", "Kraft", "mN"}}); }, {"c.csv:1:3", "header says 'N'"});
  expect_refusal([&] { resolve("Kraft\n1\n", {kForce}, {{"force", "Kraft", ""}}); }, {"c.csv:1:1", "no unit", "Kraft:UNIT"});
  expect_refusal([&] { resolve("Kraft [N]\n1\n", {kForce, kDisp}, {{"force", "Kraft", ""}, {"displacement", "Kraft", "mm"}}); },
                 {"mapped to two roles"});
  expect_refusal([] { check_mapping_roles({{"weight", "G", ""}}, {kForce, kDisp}); },
                 {"unknown role 'weight'", "force, displacement"});
  expect_refusal([] { check_mapping_roles({{"force", "A", ""}, {"force", "B", ""}}, {kForce}); }, {"mapped twice"});
}

// A mapped column's unit written name_unit is the header's unit like "Name (unit)": the file's own
// header maps as it is, and a mapping's unit that differs from it is refused, never preferred.
TEST(Columns, AMappedNameUnitHeaderKeepsItsUnit) {
  const Role kTime{"time", "time", {"time"}, kTimeUnits, std::nullopt, true, false};
  const Role kFraction{"dh_h0", "dh/h0", {"dh_h0"}, kPercentUnits, 1.0, true, false};
  const auto own = resolve("force_N\n1\n", {kForce}, {{"force", "force_N", ""}});
  EXPECT_EQ(own[0].unit, "N");
  EXPECT_DOUBLE_EQ(own[0].to_si, 1.0);
  EXPECT_DOUBLE_EQ(resolve("Kraft_mN\n1\n", {kForce}, {{"force", "Kraft_mN", ""}})[0].to_si, 1e-3);
  EXPECT_DOUBLE_EQ(resolve("time_h\n1\n", {kTime}, {{"time", "time_h", ""}})[0].to_si, 3600.0);
  EXPECT_DOUBLE_EQ(resolve("dh_h0_percent\n1\n", {kFraction}, {{"dh_h0", "dh_h0_percent", ""}})[0].to_si, 0.01);
  EXPECT_DOUBLE_EQ(resolve("dh_h0\n1\n", {kFraction}, {{"dh_h0", "dh_h0", ""}})[0].to_si, 1.0);  // h0 is no unit
  expect_refusal([&] { resolve("force_N\n1\n", {kForce}, {{"force", "force_N", "mN"}}); },
                 {"c.csv:1:1", "gives the unit 'mN' but the header says 'N'"});
  expect_refusal([&] { resolve("time_h\n1\n", {kTime}, {{"time", "time_h", "s"}}); }, {"header says 'h'"});
}

TEST(Columns, SettlesTheDecimalMarkOverNumericColumnsOnly) {
  Table t = parse_csv("sample;force_N\nw4.05_01;1,5\nw4.05_02;2\n", "d.csv");
  resolve_columns(t, {kId, kForce}, {});
  EXPECT_EQ(t.decimal, ',');
  EXPECT_DOUBLE_EQ(t.number(0, 1), 1.5);
}

}  // namespace
}  // namespace swelldem::io
