// report/calibrate_report.hpp — how a calibration leaves the program.
//
// One function writes every file of a CalibrationResult into a staged output folder: the fit's
// files (fit.json, fit_residuals.csv, fit.png), the scene as run (scene.toml), the ensemble's
// band (band.csv: x, mean, lo, hi, sd, and the two sources of sd), every member's curve
// (members.csv), the measured curve against the band (residuals.csv: mean, lo, hi, residual =
// mean − measured, z, inside), compare.png (band, mean, members, measurement), calibrate.json and
// report.md, which refers only to files written beside it. A single-member run also writes the
// run's own curve.csv, summary.json and curve.png.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swelldem/workflow/calibrate.hpp"
#include "swelldem/io/output.hpp"

namespace swelldem::report {

// calibrate(), then every file into options.out, committed once all are written. Returns the files.
std::vector<std::string> calibrate_and_write(const CalibrateOptions& options, CalibrationResult& result);
// Writes the files into `out` (not committed); returns their names.
std::vector<std::string> write_calibration(const io::OutputDir& out, const CalibrationResult& r, bool plots);
// The summary written as calibrate.json and printed by `calibrate --json`.
nlohmann::json calibration_json(const CalibrationResult& r);
// The few lines `swelldem calibrate` prints.
std::string calibration_text(const CalibrationResult& r, const std::string& out);

}  // namespace swelldem::report
