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
CLI::Validator fraction();       // in [0, 1): a standard deviation of dh/h0, say
// A regular file that this process can read (not a folder, a device or a pipe).
CLI::Validator input_file();

// The one conversion of every numeric option (io/number.hpp), added to each option of `app` and of
// its subcommands whose type is a number (CLI11's FLOAT, INT, UINT): text that is a number but
// overflows, underflows, exceeds the magnitude bound, is not finite, or is negative for an unsigned
// option (a seed that would wrap) is refused naming the option (exit 2). The text that passes is
// rewritten in its canonical form, so CLI11 converts exactly what was checked ("010" is ten, not
// an octal eight). Call after every option is declared.
void check_every_number(CLI::App& app);

// The bound of every --threads: at most the cores of this machine or 4, whichever is larger
// (threads beyond the cores only wait for each other; a run of 1000 threads never ends).
int max_threads();
CLI::Validator thread_count(int least);  // in [least, max_threads()]

// Throws InputError "OPTION: WHY".
[[noreturn]] void refuse_option(std::string_view option, const std::string& why);

}  // namespace swelldem::cli
