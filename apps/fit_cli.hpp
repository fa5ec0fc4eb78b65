// apps/fit_cli.hpp — the options of the stiffness fit, shared by `fit` and `calibrate`.
//
// Both commands fit eq. 2 the same way, so they take the same options with the
// same names, help and defaults: this file adds them to a subcommand and turns
// what was parsed into fit::FitOptions. Options of the input file (window,
// diameter, columns) belong to each command.
//
// Usage:
//   auto fit = std::make_shared<FitCli>();
//   add_fit_options(*cmd, *fit);              // before parsing; `fit` must outlive it
//   fit::FitOptions opt = fit_options(*fit);  // in the callback; a contradiction is an InputError naming the options
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::cli {

struct FitCli {
  std::string mode = "two-stage", weights = "se", loss = "none";
  double loss_scale = 0.0;
  std::string beta = "auto";
  std::vector<std::string> fix, free;
  std::string brittle = "include";
  int starts = 3, max_iterations = 200;
  double min_r2 = 0.95, flag_z = 3.5;
  double lack_of_fit_level = 0.01;
  bool accept_lack_of_fit = false;
  CLI::Option* beta_option = nullptr;  // to tell a given --beta from its default
};

void add_fit_options(CLI::App& command, FitCli& o);
fit::FitOptions fit_options(const FitCli& o);

// How a compression record becomes the points of its stiffness: contact,
// breaks, cycles (fit/test_curve.hpp). Shared by `fit` and `calibrate`; the
// words are the library's (the Python module takes the same ones).
using RecordCli = RecordWords;

void add_record_options(CLI::App& command, RecordCli& o);
// Sets the contact, break and cycle fields of `c` from what was parsed.
void apply_record_options(const RecordCli& o, fit::CompressionOptions& c);

}  // namespace swelldem::cli
