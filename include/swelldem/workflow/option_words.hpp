// workflow/option_words.hpp — the options of a fit and of a lab file's reading as a user words them.
//
// The command line (`swelldem fit`, `calibrate`) and the Python module (`swelldem.fit(...)`) take
// the same options under the same names: --beta auto|free|fixed, --fix NAME=VALUE, --free NAME,
// --column ROLE=HEADER[:unit], --delimiter ';', ... Turning those words into fit::FitOptions and
// io::ReadOptions involves choices (how --beta, --fix beta_k and --free beta_k combine) that must
// be made once, so that both front ends give the same fit bit for bit: they live here, not in
// either front end. Each value is checked as the command line checks it; a refusal is an
// InputError that names the option ("--starts: must be in [1, 100], got 0").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/io/table.hpp"

namespace swelldem {

// The fit of eq. 2, in the words of `swelldem fit --help` (defaults as there).
struct FitWords {
  std::string mode = "two-stage", weights = "se", loss = "none";
  double loss_scale = 0.0;  // 0: the loss's own default
  std::string beta = "auto";
  bool beta_given = false;  // --beta was given (auto with --free beta_k is then a contradiction)
  std::vector<std::string> fix, free;
  std::string brittle = "include";
  int starts = 3, max_iterations = 200;
  double min_r2 = 0.95, flag_z = 3.5;
  double lack_of_fit_level = 0.01;
  bool accept_lack_of_fit = false;
};

// The fit's options; refuses a value out of its range or options that contradict each other.
fit::FitOptions fit_options(const FitWords& words);

// How a compression record becomes the points of its stiffness (fit/contact.hpp, fit/test_curve.hpp),
// in the words of `swelldem fit --help`: --contact toe|onset|off, --contact-sd, --baseline-readings,
// --at-break end|keep, --cyclic first|mean, --cycle-tolerance (defaults as there).
struct RecordWords {
  std::string contact = "toe";
  double contact_sd = 5.0;
  std::size_t baseline_readings = 5;
  std::string at_break = "keep";
  std::string cyclic = "first";
  double cycle_tolerance = 0.05;
};

// Sets the contact, break and cycle fields of `c`; refuses a value out of its range.
void apply_record_words(const RecordWords& words, fit::CompressionOptions& c);

// How to read a lab file: --column ROLE=HEADER[:unit] (repeatable), --header-row N (0: detected),
// --delimiter ',', ';' or tab (also "comma", "semicolon", "\t"; empty: detected), --decimal '.' or
// ',' (empty: detected).
struct ReadWords {
  std::vector<std::string> columns;
  long header_row = 0;
  std::string delimiter, decimal;
};

// The separator a --delimiter word names, 0 when it names none.
char separator_of(const std::string& word);
io::ReadOptions read_options(const ReadWords& words);

}  // namespace swelldem
