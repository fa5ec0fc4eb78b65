#include "option_groups.hpp"

#include "fit_cli.hpp"
#include "input_cli.hpp"
#include "options.hpp"
#include "swelldem/fit/compression.hpp"

namespace swelldem::cli {

CLI::Option* add_scene_options(CLI::App& command, SceneArgs& scene, const std::string& config_help,
                               const std::string& set_help) {
  CLI::Option* config = command.add_option("--config", scene.config, config_help)->capture_default_str()->check(input_file());
  command.add_option("--set", scene.sets, set_help);
  return config;
}

CLI::Option* add_threads_option(CLI::App& command, int& threads, const std::string& help, int min) {
  return command.add_option("--threads", threads, help)->check(thread_count(min));
}

CLI::Option* add_output_options(CLI::App& command, OutputArgs& output, const OutputHelp& help) {
  CLI::Option* out = help.out.empty() ? nullptr : command.add_option("--out", output.out, help.out);
  if (!help.no_plot.empty()) command.add_flag("--no-plot", output.no_plot, help.no_plot);
  if (!help.json.empty()) command.add_flag("--json", output.json, help.json);
  if (!help.quiet.empty()) command.add_flag("--quiet", output.quiet, help.quiet);
  return out;
}

void add_compression_options(CLI::App& command, CompressionArgs& args, const CompressionHelp& help) {
  command.add_option("--compression", args.compression, help.compression)->capture_default_str()->check(input_file());
  add_input_options(command, args.input, fit::compression_column_roles(), "compression-test CSV or its test files");
  command.add_option("--window-um", args.window_um, "displacement window of the compression fit, um")
      ->capture_default_str()
      ->check(positive());
  add_fit_options(command, args.fit);
  command.add_option("--noise-sd", args.noise_sd, help.noise_sd)->capture_default_str()->check(help.noise_sd_check);
}

void add_measured_options(CLI::App& command, MeasuredArgs& args, const std::string& curves) {
  add_input_options(command, args.input, measured_column_roles(), curves, "measured-");
  add_logger_options(command, args.t0_h, args.h0_mm, args.t0_at);
}

LoggerOptions measured_logger_options(const MeasuredArgs& args) { return logger_options(args.t0_h, args.h0_mm, args.t0_at); }

}  // namespace swelldem::cli
