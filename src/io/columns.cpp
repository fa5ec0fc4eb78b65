#include "swelldem/io/columns.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace swelldem::io {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::string lower(std::string_view s) {
  std::string t = trim(s);
  for (char& c : t)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return t;
}

// "Load [N]" -> {"load", "N", true}; "Load" -> {"load", "", false}.
struct Header {
  std::string name;
  std::string unit;
  bool bracketed = false;
};

Header split_header(std::string_view cell) {
  const std::string c = trim(cell);
  if (c.size() >= 2 && (c.back() == ')' || c.back() == ']')) {
    const auto open = c.rfind(c.back() == ')' ? '(' : '[');
    if (open != std::string::npos) return {lower(c.substr(0, open)), trim(c.substr(open + 1, c.size() - open - 2)), true};
  }
  return {lower(c), "", false};
}

std::string strip_brackets(std::string_view cell) {
  const std::string c = trim(cell);
  if (c.size() >= 2 && ((c.front() == '(' && c.back() == ')') || (c.front() == '[' && c.back() == ']')))
    return trim(c.substr(1, c.size() - 2));
  return c;
}

bool is_name(const Role& r, const std::string& n) { return std::find(r.names.begin(), r.names.end(), n) != r.names.end(); }

const Unit* find_unit(const Role& r, std::string_view u) {
  for (const Unit& x : r.units)
    if (x.spelling == u) return &x;
  return nullptr;
}

// One unit text and the cell it was read from.
struct UnitText {
  std::string text;
  Location at;
};

bool same_unit(const Role& r, const std::string& a, const std::string& b) {
  const Unit* ua = find_unit(r, a);
  const Unit* ub = find_unit(r, b);
  return a == b || (ua != nullptr && ub != nullptr && ua->to_si == ub->to_si);
}

// Adds the units row's cell of column c to `unit`; two units that disagree are refused.
void add_units_row(const Table& t, int c, const Role& r, UnitText& unit) {
  if (t.units.empty() || t.units[static_cast<std::size_t>(c)].empty()) return;
  const std::string u = strip_brackets(t.units[static_cast<std::size_t>(c)]);
  const Location at{t.file, t.units_line, c + 1L, t.header[static_cast<std::size_t>(c)]};
  if (unit.text.empty()) {
    unit = {u, at};
  } else if (!u.empty() && !same_unit(r, u, unit.text)) {
    throw InputError(at, fmt::format("the units row says '{}' but the column's name says '{}': give one unit", u,
                                     unit.text));
  }
}

// The unit a column of role r carries when its name is one of r's names, or nullopt.
std::optional<UnitText> match(const Table& t, int c, const Role& r) {
  const std::string& cell = t.header[static_cast<std::size_t>(c)];
  const Location at{t.file, t.header_line, c + 1L, cell};
  const Header h = split_header(cell);
  std::optional<UnitText> unit;
  if (h.bracketed && is_name(r, h.name)) {
    unit = UnitText{h.unit, at};
  } else if (!h.bracketed && is_name(r, h.name)) {
    unit = UnitText{"", at};
  } else if (const auto us = cell.rfind('_'); !h.bracketed && us != std::string::npos) {
    const std::string prefix = lower(cell.substr(0, us));
    const std::string suffix = cell.substr(us + 1);
    if (is_name(r, prefix) && (find_unit(r, suffix) != nullptr || (!r.loose && prefix == r.names.front())))
      unit = UnitText{suffix, at};
  }
  if (unit) add_units_row(t, c, r, *unit);
  return unit;
}

// The column's factor to SI, or a refusal at the cell that holds (or lacks) the unit.
ResolvedColumn finish(const Table& t, int c, const Role& r, const UnitText& unit, bool mapped) {
  ResolvedColumn col{c, 1.0, "", t.header[static_cast<std::size_t>(c)]};
  const std::string how = mapped ? fmt::format(" (or --column {}={}:UNIT)", r.key, col.header) : "";
  if (r.units.empty()) {
    if (!unit.text.empty() && unit.text != "-")
      throw InputError(unit.at, fmt::format("the {} takes no unit (got '{}')", r.what, unit.text));
    return col;
  }
  if (unit.text.empty()) {
    if (r.unitless) {
      col.to_si = *r.unitless;
      return col;
    }
    throw InputError(unit.at, fmt::format("column '{}' would be the {} but has no unit: write it as '{} ({})' or "
                                          "'{}_{}', or give the unit in a units row below the names{}; accepted "
                                          "units: {}",
                                          col.header, r.what, col.header, r.units.front().spelling, r.names.front(),
                                          r.units.front().spelling, how, unit_list(r.units)));
  }
  const Unit* u = find_unit(r, unit.text);
  if (u == nullptr)
    throw InputError(unit.at, fmt::format("unit '{}' of column '{}' is not known for the {}; accepted units: {}",
                                          unit.text, col.header, r.what, unit_list(r.units)));
  col.to_si = u->to_si;
  col.unit = std::string(u->canonical);
  return col;
}

std::string names_row(const Table& t) {
  std::string s;
  for (std::size_t c = 0; c < t.header.size(); ++c) s += fmt::format("{}'{}'", c == 0 ? "" : ", ", t.header[c]);
  return s;
}

// The column a --column mapping names: its whole cell or its name without the unit.
int find_mapped(const Table& t, const ColumnMapping& m) {
  const std::string want = lower(m.header);
  std::vector<int> found;
  for (std::size_t c = 0; c < t.header.size(); ++c)
    if (lower(t.header[c]) == want || split_header(t.header[c]).name == want) found.push_back(static_cast<int>(c));
  const Location row{t.file, t.header_line, 0, ""};
  if (found.empty())
    throw InputError(row, fmt::format("--column {}={}: no column named '{}' in the names row; its columns: {}", m.role,
                                      m.header, m.header, names_row(t)));
  if (found.size() > 1)
    throw InputError(row, fmt::format("--column {}={}: two columns are named so, '{}' (column {}) and '{}' (column "
                                      "{}): give the whole header",
                                      m.role, m.header, t.header[static_cast<std::size_t>(found[0])], found[0] + 1,
                                      t.header[static_cast<std::size_t>(found[1])], found[1] + 1));
  return found.front();
}

// The unit a header cell writes itself: "Load (N)", "Load [N]", or "force_N" (the part after the last
// '_' when it is a unit swelldem knows: "dh_h0" carries none, "time_h" hours).
std::string header_unit(std::string_view cell) {
  const Header h = split_header(cell);
  if (h.bracketed) return h.unit;
  const std::string c = trim(cell);
  const auto us = c.rfind('_');
  if (us == std::string::npos) return "";
  const std::string suffix = c.substr(us + 1);
  return is_known_unit(suffix) ? suffix : "";
}

// The mapped column c of role r, with its unit from the mapping, the header or the units row; a
// mapping's unit that differs from the header's is refused, never preferred.
ResolvedColumn resolve_mapped(const Table& t, const Role& r, const ColumnMapping& m, int c) {
  const Location at{t.file, t.header_line, c + 1L, t.header[static_cast<std::size_t>(c)]};
  UnitText unit{header_unit(t.header[static_cast<std::size_t>(c)]), at};
  if (!m.unit.empty()) {
    if (!unit.text.empty() && !same_unit(r, m.unit, unit.text))
      throw InputError(at, fmt::format("--column {}={}:{} gives the unit '{}' but the header says '{}'", m.role,
                                       m.header, m.unit, m.unit, unit.text));
    unit.text = m.unit;
  }
  add_units_row(t, c, r, unit);
  return finish(t, c, r, unit, true);
}

// The one column whose name is the role's, or a refusal naming two of them.
ResolvedColumn resolve_named(const Table& t, const Role& r, std::vector<bool>& claimed) {
  ResolvedColumn found;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    if (claimed[c]) continue;
    const auto unit = match(t, static_cast<int>(c), r);
    if (!unit) continue;
    ResolvedColumn col;
    try {
      col = finish(t, static_cast<int>(c), r, *unit, false);
    } catch (const InputError&) {
      if (r.loose) continue;
      throw;
    }
    if (found.present())
      throw InputError(Location{t.file, t.header_line, static_cast<long>(c + 1), t.header[c]},
                       fmt::format("two columns could be the {}: '{}' (column {}) and '{}' (column {}); keep one, "
                                   "or choose with --column {}=HEADER",
                                   r.what, found.header, found.index + 1, t.header[c], c + 1, r.key));
    found = col;
  }
  if (!found.present() && r.required)
    throw InputError(Location{t.file, t.header_line, 0, ""},
                     fmt::format("no column for the {}: expected {}, or one mapped with --column {}=HEADER[:unit]; "
                                 "the names row (this line) holds {}",
                                 r.what, describe(r), r.key, names_row(t)));
  if (found.present()) claimed[static_cast<std::size_t>(found.index)] = true;
  return found;
}

}  // namespace

std::string describe(const Role& r) {
  std::string names;
  for (std::size_t i = 0; i < r.names.size(); ++i)
    names += fmt::format("{}{}", i == 0 ? "" : (i + 1 == r.names.size() ? " or " : ", "), r.names[i]);
  if (r.units.empty()) return fmt::format("a column named {}", names);
  const std::string u = std::string(r.units.front().spelling);
  const std::string first = r.names.front();
  if (r.unitless)
    return fmt::format("a column named {} (no unit for a fraction, or a unit: {})", names, unit_list(r.units));
  return fmt::format("a column named {} with its unit ({}), as {}_{}, '{} ({})', '{} [{}]' or a units row", names,
                     unit_list(r.units), first, u, first, u, first, u);
}

void check_mapping_roles(const std::vector<ColumnMapping>& mappings, const std::vector<Role>& roles) {
  std::string keys;
  for (std::size_t i = 0; i < roles.size(); ++i) keys += (i == 0 ? "" : ", ") + roles[i].key;
  for (std::size_t i = 0; i < mappings.size(); ++i) {
    const auto& m = mappings[i];
    if (std::none_of(roles.begin(), roles.end(), [&](const Role& r) { return r.key == m.role; }))
      throw InputError(fmt::format("--column {}={}: unknown role '{}'; the roles are {}", m.role, m.header, m.role, keys));
    for (std::size_t j = 0; j < i; ++j)
      if (mappings[j].role == m.role)
        throw InputError(fmt::format("--column {}: the role is mapped twice ('{}' and '{}')", m.role,
                                     mappings[j].header, m.header));
  }
}

std::vector<ResolvedColumn> resolve_columns(Table& t, const std::vector<Role>& roles,
                                            const std::vector<ColumnMapping>& mappings) {
  std::vector<ResolvedColumn> out(roles.size());
  std::vector<bool> claimed(t.header.size(), false), done(roles.size(), false);
  for (std::size_t i = 0; i < roles.size(); ++i)
    for (const auto& m : mappings) {
      if (m.role != roles[i].key) continue;
      const int index = find_mapped(t, m);
      const auto c = static_cast<std::size_t>(index);
      if (claimed[c])
        throw InputError(Location{t.file, t.header_line, index + 1L, t.header[c]},
                         fmt::format("--column: column '{}' is mapped to two roles", t.header[c]));
      out[i] = resolve_mapped(t, roles[i], m, index);
      claimed[c] = true;
      done[i] = true;
    }
  for (std::size_t i = 0; i < roles.size(); ++i)
    if (!done[i]) out[i] = resolve_named(t, roles[i], claimed);
  std::vector<int> numeric;
  for (std::size_t i = 0; i < roles.size(); ++i)
    if (out[i].present() && !roles[i].units.empty()) numeric.push_back(out[i].index);
  settle_decimal(t, numeric);
  return out;
}

}  // namespace swelldem::io
