// apps/input_cli.hpp — the options that say how to read a lab file, shared by
// every command that reads one (fit, compare, calibrate).
//
// --column ROLE=HEADER[:unit] (repeatable), --header-row N, --delimiter and
// --decimal fill the ReadWords that the Python module fills too
// (workflow/option_words.hpp), which read_options() turns into an
// io::ReadOptions; detection does the rest. Syntax errors
// are usage errors found by CLI11 while parsing, before any file is read;
// a header or unit that the file does not have is an input error of the file.
// A command that reads two lab files adds the options twice, the second time
// with a prefix (calibrate: --measured-column, ...).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "swelldem/compare/compare.hpp"
#include "swelldem/io/table.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::cli {

// Adds --<prefix>column, --<prefix>header-row, --<prefix>delimiter and
// --<prefix>decimal to `cmd`. `roles` are the ROLE words --column accepts;
// `file` names the file they apply to in the help text.
void add_input_options(CLI::App& cmd, ReadWords& args, const std::vector<std::string>& roles, const std::string& file,
                       const std::string& prefix = "");

// --t0-h (the swelling start on a logger file's time axis, h) and --h0-mm
// (the sample height at it, for a settlement or swell reading), shared by
// compare and calibrate; logger_options() converts them to SI.
void add_logger_options(CLI::App& cmd, double& t0_h, double& h0_mm);
LoggerOptions logger_options(double t0_h, double h0_mm);

}  // namespace swelldem::cli
