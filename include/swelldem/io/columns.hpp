// io/columns.hpp — which column of a lab table holds which quantity, in which unit.
//
// A reader names the quantities it wants as Roles (a test id, a displacement,
// a force, ...), each with the names a lab may give it and the units it
// accepts. A column is a role's when its name is one of the role's names,
// case and surrounding spaces ignored, written one of three ways:
//   name_unit     swelldem's own spelling: force_mN, displacement_um
//   Name (unit)   or Name [unit]: "Load (N)", "Extension [mm]"
//   Name          with its unit in the units row below the names row
// or when the user maps it: `--column force=Kraft` (unit from the header or
// the units row) or `--column force=Kraft:N`. A mapped role takes only its
// mapped column; the others are not looked at for it.
//
// Nothing is guessed: a column with a role's name but no unit, or a unit the
// role does not accept, is refused at the cell holding the unit; two columns
// that could be one role are refused naming both; a required role that no
// column has is refused with the accepted spellings and the names row found.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "swelldem/io/table.hpp"
#include "swelldem/io/units.hpp"

namespace swelldem::io {

struct Role {
  std::string key;                  // the ROLE of --column: "force"
  std::string what;                 // in messages: "force"
  std::vector<std::string> names;   // lower case, swelldem's own first: "force", "load"
  std::span<const Unit> units;      // accepted units; empty: a text column (a test id, a file name)
  std::optional<double> unitless;   // factor when no unit is given; unset: a unit is required
  bool required = true;
  // Loose roles have short names a lab may use for something else (x, w): a
  // column with such a name but no accepted unit is ignored, not refused.
  bool loose = false;
};

struct ResolvedColumn {
  int index = -1;        // -1: an optional role no column has
  double to_si = 1.0;
  std::string unit;      // canonical spelling ("um"); empty: no unit (a fraction, a text column)
  std::string header;    // the names-row cell
  bool present() const { return index >= 0; }
};

// Finds the column of every role, in the order of `roles`, then settles the
// table's decimal mark over the numeric columns found (io::settle_decimal).
// Mappings whose role is not in `roles` are left for another file of the same
// input (a manifest's test files); check_mapping_roles() refuses unknown ones.
std::vector<ResolvedColumn> resolve_columns(Table& table, const std::vector<Role>& roles,
                                            const std::vector<ColumnMapping>& mappings);

// Refuses a mapping whose role is none of `roles` (listing the roles) and a role mapped twice.
void check_mapping_roles(const std::vector<ColumnMapping>& mappings, const std::vector<Role>& roles);

// How a column of `role` is written, for messages.
std::string describe(const Role& role);

}  // namespace swelldem::io
