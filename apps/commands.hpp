// apps/commands.hpp — the subcommands of the `swelldem` program.
//
// Each subcommand lives in its own apps/cmd_<name>.cpp: add_<name>() declares its options (the
// ones every command shares through option_groups.hpp) and hands them to a run function that
// turns them into the library's options, calls the workflow and the report writer, and prints
// what the user reads. Everything computed or written is library code; a progress line is the
// app's (report::Progress), given to the workflow as a callback. A subcommand's callback throws on
// error; main() prints the message and returns a non-zero exit code.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace swelldem::cli {

void add_model1d(CLI::App& root);
void add_regime_map(CLI::App& root);
void add_simulate(CLI::App& root);
void add_compare(CLI::App& root);
void add_calibrate(CLI::App& root);
void add_sweep(CLI::App& root);
void add_synth_oedometer(CLI::App& root);
void add_fit(CLI::App& root);
void add_synth_compression(CLI::App& root);
void add_prepare(CLI::App& root);
void add_infer(CLI::App& root);

// The registered contact laws and swelling drivers with their summaries, for --help.
std::string registry_help();

}  // namespace swelldem::cli
