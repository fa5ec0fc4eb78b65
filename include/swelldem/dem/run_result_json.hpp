// dem/run_result_json.hpp — a run's result as a JSON value and back, every field exactly.
//
// Results made on another MPI rank reach rank 0 as bytes (distribute/distribute.hpp). This is their JSON
// form: every field of RunResult and of each CurvePoint, under its own name, numbers as numbers.
// Encoded with MessagePack (distribute::to_bytes), which stores each double's bits, a result read
// back equals the one written bit for bit, NaN and infinities included. (JSON text would not:
// it has no NaN.) A field added to RunResult or CurvePoint must be added here too; the unit's
// source checks the structs' sizes so that a forgotten one fails to compile.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "swelldem/dem/simulation.hpp"

namespace swelldem::dem {

nlohmann::json run_result_to_json(const RunResult& r);
// Throws InputError naming the field when a value is missing or of the wrong type.
RunResult run_result_from_json(const nlohmann::json& j);

}  // namespace swelldem::dem
