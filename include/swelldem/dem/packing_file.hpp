// dem/packing_file.hpp — a prepared packing written to a file and read back, bit for bit.
//
// A packing file is JSON (UTF-8), so it can be read and checked by eye:
//   {"format": "swelldem-packing", "version": 1, "scene": {every scene key},
//    "cloud_height", "h0", "deposition_steps", "loading_steps",
//    "deposited": STATE, "loaded": STATE}
//   STATE = {"time", "steps",
//            "particles": {"x", "y", "vx", "vy", "omega", "r", "k": one array each},
//            "plate": {"active", "y", "v", "mass", "load"},
//            "pairs": {"i", "j", "ft"}      tangential history of the pairs that carry one,
//            "walls": {"left"|"right"|"bottom"|"plate": {"i", "ft"}}   the same for wall contacts}
// Numbers are written in the shortest form that reads back to the same double, and masses and
// inertias are rebuilt from r and rho as the preparation made them, so a packing read back and
// swelled gives the same bits as the run that prepared it. Reading checks everything (format,
// version, every key, array lengths, finite values, indices) and refuses a bad file with its name
// and the place (line and column for a JSON syntax error, the JSON path otherwise).
#pragma once

#include <filesystem>
#include <string>

#include "swelldem/dem/preparation.hpp"

namespace swelldem::dem {

std::string packing_json(const Packing& packing);
// Parses packing text; `name` is used in messages and becomes the packing's source.
Packing parse_packing(const std::string& text, const std::string& name);
Packing read_packing(const std::filesystem::path& path);

// The file name `swelldem prepare` gives the packing of a seed: packing_<seed>.json.
std::string packing_file_name(std::uint64_t seed);

}  // namespace swelldem::dem
