// apps/options.hpp — checks of command line values, each refusal naming its option.
//
// The checks are CLI11 validators, so each is declared beside its option and
// listed by --help. A refusal is a CLI::ValidationError ("--tau: must be a
// finite number > 0, got -1"), which main() turns into exit 2 (bad input);
// text that is not a number at all is left to CLI11's conversion, a usage
// error (exit 1). Checks that involve two options, or an option and a scene,
// throw InputError from the command's callback through refuse_option().
#pragma once

#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

namespace swelldem::cli {

CLI::Validator positive();       // finite and > 0
CLI::Validator non_negative();   // finite and >= 0
CLI::Validator finite();         // any finite number
CLI::Validator unit_interval();  // in (0, 1]
// A regular file that this process can read (not a folder, a device or a pipe).
CLI::Validator input_file();

// Throws InputError "OPTION: WHY".
[[noreturn]] void refuse_option(std::string_view option, const std::string& why);

}  // namespace swelldem::cli
