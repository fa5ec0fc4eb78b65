// RunResult <-> JSON (see run_result_json.hpp).
#include "swelldem/dem/run_result_json.hpp"

#include <array>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "swelldem/error.hpp"

namespace swelldem::dem {
namespace {

// Every field is listed below; a new one changes these sizes (LP64, libstdc++) and must be added.
#if defined(__GLIBCXX__) && defined(__LP64__)
static_assert(sizeof(CurvePoint) == 72, "CurvePoint changed: update run_result_json (1 long, 8 doubles)");
static_assert(sizeof(RunResult) == 216,
              "RunResult changed: update run_result_json (11 doubles, 6 longs, 2 bools, the curve, the message, "
              "the guard and the cause)");
#endif

template <class T>
void read(const nlohmann::json& j, const char* key, T& value) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(fmt::format("run result: '{}' is missing", key));
  try {
    value = it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(fmt::format("run result: '{}' has the wrong type", key));
  }
}

// The guard and the cause by name (guards.hpp), read back through the same names.
template <class E>
E enum_from_name(const nlohmann::json& j, const char* key, E last) {
  std::string name;
  read(j, key, name);
  for (int v = 0; v <= static_cast<int>(last); ++v)
    if (to_string(static_cast<E>(v)) == name) return static_cast<E>(v);
  throw InputError(fmt::format("run result: '{}' has the unknown value '{}'", key, name));
}

// The curve's double fields, each stored as the array under its key; `step`,
// the one integer field, is written and read on its own.
struct CurveColumn {
  const char* key;
  double CurvePoint::*member;
};
constexpr std::array<CurveColumn, 8> kCurveColumns{{{"t", &CurvePoint::t},
                                                    {"x", &CurvePoint::x},
                                                    {"h", &CurvePoint::h},
                                                    {"dh_h0", &CurvePoint::dh_h0},
                                                    {"kinetic_energy", &CurvePoint::kinetic_energy},
                                                    {"unbalanced_force", &CurvePoint::unbalanced_force},
                                                    {"max_overlap_ratio", &CurvePoint::max_overlap_ratio},
                                                    {"coordination", &CurvePoint::coordination}}};

// The points as one array per field (compact, and each array reads back in one go).
nlohmann::json curve_to_json(const std::vector<CurvePoint>& c) {
  nlohmann::json j = nlohmann::json::object();
  auto column = [&](const char* key, auto member) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& p : c) a.push_back(p.*member);
    j[key] = std::move(a);
  };
  column("step", &CurvePoint::step);
  for (const auto& col : kCurveColumns) column(col.key, col.member);
  return j;
}

std::vector<CurvePoint> curve_from_json(const nlohmann::json& j) {
  std::vector<long> step;
  read(j, "step", step);
  std::vector<CurvePoint> c(step.size());
  for (std::size_t k = 0; k < c.size(); ++k) c[k].step = step[k];
  for (const auto& col : kCurveColumns) {
    std::vector<double> v;
    read(j, col.key, v);
    if (v.size() != c.size())
      throw InputError(
          fmt::format("run result: curve column '{}' has {} values, not {}", col.key, v.size(), c.size()));
    for (std::size_t k = 0; k < c.size(); ++k) c[k].*(col.member) = v[k];
  }
  return c;
}

}  // namespace

nlohmann::json run_result_to_json(const RunResult& r) {
  return {{"h0", r.h0},
          {"curve", curve_to_json(r.curve)},
          {"complete", r.complete},
          {"stop_message", r.stop_message},
          {"stop_guard", to_string(r.stop_guard)},
          {"stop_cause", to_string(r.stop_cause)},
          {"steps", r.steps},
          {"swelling_steps", r.swelling_steps},
          {"deposition_steps", r.deposition_steps},
          {"loading_steps", r.loading_steps},
          {"packing_reloaded", r.packing_reloaded},
          {"wall_s", r.wall_s},
          {"particle_steps_per_s", r.particle_steps_per_s},
          {"peak_dh_h0", r.peak_dh_h0},
          {"peak_x", r.peak_x},
          {"final_dh_h0", r.final_dh_h0},
          {"final_x", r.final_x},
          {"plate_mass", r.plate_mass},
          {"tau", r.tau},
          {"dt_min", r.dt_min},
          {"dt_max", r.dt_max},
          {"neighbour_builds", r.neighbour_builds},
          {"unconverged_increments", r.unconverged_increments}};
}

RunResult run_result_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("run result: not an object");
  RunResult r;
  read(j, "h0", r.h0);
  const auto curve = j.find("curve");
  if (curve == j.end() || !curve->is_object()) throw InputError("run result: 'curve' is missing");
  r.curve = curve_from_json(*curve);
  read(j, "complete", r.complete);
  read(j, "stop_message", r.stop_message);
  r.stop_guard = enum_from_name(j, "stop_guard", Guard::not_settled);
  r.stop_cause = enum_from_name(j, "stop_cause", Cause::settling);
  read(j, "steps", r.steps);
  read(j, "swelling_steps", r.swelling_steps);
  read(j, "deposition_steps", r.deposition_steps);
  read(j, "loading_steps", r.loading_steps);
  read(j, "packing_reloaded", r.packing_reloaded);
  read(j, "wall_s", r.wall_s);
  read(j, "particle_steps_per_s", r.particle_steps_per_s);
  read(j, "peak_dh_h0", r.peak_dh_h0);
  read(j, "peak_x", r.peak_x);
  read(j, "final_dh_h0", r.final_dh_h0);
  read(j, "final_x", r.final_x);
  read(j, "plate_mass", r.plate_mass);
  read(j, "tau", r.tau);
  read(j, "dt_min", r.dt_min);
  read(j, "dt_max", r.dt_max);
  read(j, "neighbour_builds", r.neighbour_builds);
  read(j, "unconverged_increments", r.unconverged_increments);
  return r;
}

}  // namespace swelldem::dem
