// apps/option_groups.hpp — the options several commands share, each declared in one place.
//
// A scene (--config, --set), a run's threads (--threads) and how results leave (--out, --json,
// --quiet, --no-plot) mean the same in every command, with the same checks; only the help text
// says what they mean for the command at hand, so each group takes its words as arguments.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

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

}  // namespace swelldem::cli
