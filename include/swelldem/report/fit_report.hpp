// report/fit_report.hpp — how a stiffness fit leaves the program.
//
// Kept apart from the fit so the numerics stay free of I/O: a JSON summary
// (the keys other tools rely on), the full fit.json (plus groups, tests,
// solver summary, input hash), a readable table for the terminal, the
// per-point residuals as CSV and a gnuplot figure of eq. 2 against the data.
// Water content, displacement and force are shown back in the units of the
// input file's columns; stiffness k is in N/m² (the paper's k̃/2r̄).
//
// Usage:
//   nlohmann::json j = swelldem::report::to_json(result);       // summary
//   std::cout << swelldem::report::fit_text(data, result);
//   swelldem::io::OutputDir out("results");
//   swelldem::report::write_fit_outputs(out, data, result);      // fit.json, residuals.csv, fit.png
//   out.commit();
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/io/output.hpp"

namespace swelldem::report {

// parameters → k0, beta_k, gamma_k: value, se, ci95 [low, high], fixed, dof;
// covariance and correlation (3×3, order k0, beta_k, gamma_k); rmse, r2,
// n_tests, n_groups, n_points, flagged_tests, converged, mode, weights, loss,
// reduced_chi2, dof, covariance_scaled; beta_k also has chosen_by ("data" or
// "options") and why; lack_of_fit (tested, p_value, rejected, level,
// accepted, statistic, dof, method, worst_groups); brittle (handling,
// n_brittle, n_excluded).
nlohmann::json to_json(const fit::FitResult& result);
// The summary plus input (file, sha256, test_files, columns), options, groups,
// tests and the solver summary: the content of fit.json.
nlohmann::json fit_json(const fit::CompressionData& data, const fit::FitResult& result);
// Every test file a manifest named and that was read, in the manifest's order:
// [{"test_id", "file" (as resolved against the manifest's folder), "sha256"}, ...];
// an empty array for a long file (its own sha256 covers every test). fit.json and
// calibrate.json both carry it under their compression input.
nlohmann::json test_files_json(const fit::CompressionData& data);
// A table for the terminal; a rejected lack-of-fit test is said first.
std::string fit_text(const fit::CompressionData& data, const fit::FitResult& result);
// Markdown paragraphs for a report: how beta_k was chosen and why, the
// lack-of-fit test, the brittle tests.
std::string fit_decisions_markdown(const fit::CompressionData& data, const fit::FitResult& result);
// One row per sample point: test_id, water content, displacement, force (the
// file's units), in_window, line_force (the test's own line k̃ δ),
// model_force (eq. 2: k(x)·2r·δ, plus the test's random effect in global mode), residual.
std::string residuals_csv(const fit::CompressionData& data, const fit::FitResult& result);
// k against water content: single tests, group means ± sd, flagged tests, the
// fitted curve and its pointwise 95 % confidence band (.png or .svg).
void plot_fit(const std::filesystem::path& out, const fit::CompressionData& data, const fit::FitResult& result);
// fit.json, residuals.csv and (with plot) fit.png into the staged folder.
void write_fit_outputs(const io::OutputDir& out, const fit::CompressionData& data, const fit::FitResult& result,
                       bool plot = true);

}  // namespace swelldem::report
