// apps/option_groups.hpp — the options several commands share, each declared in one place.
//
// A scene (--config, --set), a run's threads (--threads) and how results leave (--out, --json,
// --quiet, --no-plot) mean the same in every command, with the same checks; only the help text
// says what they mean for the command at hand, so each group takes its words as arguments.
// The compression tests and how to read and fit them are one group too, and so is how to read
// the measured curves, for the commands that start from a fit of eq. 2 and go on to measured
// curves (calibrate, infer).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "swelldem/compare/compare.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::cli {

// --config FILE (a readable regular file, default shown) and --set key=value (repeatable).
struct SceneArgs {
  std::string config;
  std::vector<std::string> sets;
};
// Returns the --config option (a command may ask whether it was given).
CLI::Option* add_scene_options(CLI::App& command, SceneArgs& scene, const std::string& config_help,
                               const std::string& set_help);

// --threads N, from `min` (0 where 0 means automatic) to 1024.
CLI::Option* add_threads_option(CLI::App& command, int& threads, const std::string& help, int min = 1);

// --out, --json, --quiet and --no-plot; a help text left empty leaves that option out.
struct OutputArgs {
  std::string out;
  bool json = false, quiet = false, no_plot = false;
};
struct OutputHelp {
  std::string out, json, quiet, no_plot;
};
// Returns the --out option (for ->required() or a default shown).
CLI::Option* add_output_options(CLI::App& command, OutputArgs& output, const OutputHelp& help);

// --compression FILE (default shown), its reading options (--column, --header-row, --delimiter,
// --decimal), --window-um, the fit of eq. 2 (the group "Fit of eq. 2") and --noise-sd, the
// measured curve's own noise in dh/h0, whose meaning and range the command gives.
struct CompressionArgs {
  std::string compression;
  ReadWords input;
  double window_um = 25.0;
  FitWords fit;
  double noise_sd = 0.0;
};
struct CompressionHelp {
  std::string compression, noise_sd;
  CLI::Validator noise_sd_check;
};
void add_compression_options(CLI::App& command, CompressionArgs& args, const CompressionHelp& help);

// The arguments before parsing: the compression file and the noise of a workflow's default
// options (CalibrateOptions, InferOptions), the rest as `swelldem fit` has it.
template <class WorkflowOptions>
CompressionArgs compression_args(const WorkflowOptions& defaults) {
  CompressionArgs args;
  args.compression = defaults.compression;
  args.noise_sd = defaults.noise_sd;
  return args;
}

// Sets the compression file, its reading options and window, the fit and the noise of a
// workflow's options from the arguments.
template <class WorkflowOptions>
void apply_compression_options(const CompressionArgs& args, WorkflowOptions& options) {
  options.compression = args.compression;
  options.compression_options.input = read_options(args.input);
  options.compression_options.window = args.window_um * 1e-6;
  options.fit = fit_options(args.fit);
  options.noise_sd = args.noise_sd;
}

// How the measured oedometer curves are read: --measured-column, --measured-header-row,
// --measured-delimiter, --measured-decimal, and a logger's --t0-h, --h0-mm and --t0-at;
// `curves` names them in the help text.
struct MeasuredArgs {
  ReadWords input;
  double t0_h = 0.0, h0_mm = 0.0;
  std::string t0_at;
};
void add_measured_options(CLI::App& command, MeasuredArgs& args, const std::string& curves);
LoggerOptions measured_logger_options(const MeasuredArgs& args);
// Sets a workflow's reading options of its measured curves (measured_input, measured_logger).
template <class WorkflowOptions>
void apply_measured_options(const MeasuredArgs& args, WorkflowOptions& options) {
  options.measured_input = read_options(args.input);
  options.measured_logger = measured_logger_options(args);
}

}  // namespace swelldem::cli
