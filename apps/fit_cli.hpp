// apps/fit_cli.hpp — the options of the stiffness fit, shared by `fit` and `calibrate`.
//
// Both commands fit eq. 2 the same way, so they take the same options with the
// same names, help and defaults: this file adds them to a subcommand, bound
// straight into the FitWords that the Python module fills too
// (workflow/option_words.hpp), so there is one struct of the fit's words and one
// place that turns them into fit::FitOptions. Options of the input file
// (window, diameter, columns) belong to each command.
//
// Usage:
//   auto words = std::make_shared<FitWords>();
//   add_fit_options(*cmd, *words);                        // before parsing; `words` must outlive it
//   fit::FitOptions opt = swelldem::fit_options(*words);  // in the callback; a contradiction is an InputError
#pragma once

#include <cstddef>
#include <string>

#include <CLI/CLI.hpp>

#include "swelldem/fit/compression.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::cli {

// Adds the group "Fit of eq. 2"; a given --beta sets words.beta_given.
void add_fit_options(CLI::App& command, FitWords& words);

// How a compression record becomes the points of its stiffness: contact,
// breaks, cycles (fit/test_curve.hpp). Shared by `fit` and `calibrate`.
struct RecordCli {
  std::string contact = "toe";
  double contact_sd = 5.0;
  std::size_t baseline_readings = 5;
  std::string at_break = "keep";
  std::string cyclic = "first";
  double cycle_tolerance = 0.05;
};

void add_record_options(CLI::App& command, RecordCli& o);
// Sets the contact, break and cycle fields of `c` from what was parsed.
void apply_record_options(const RecordCli& o, fit::CompressionOptions& c);

}  // namespace swelldem::cli
