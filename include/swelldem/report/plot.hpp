// report/plot.hpp — figures through gnuplot.
//
// Every plot is one gnuplot script with its data inline (datablocks), so a
// figure never depends on side files and the script can be kept next to the
// image for a user to restyle. The terminal (pngcairo or svg) follows the
// output file's extension. The image is drawn to a temporary name and renamed,
// like every other output.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace swelldem::report {

// A named inline data block: `$name << EOD ... EOD`, one row per line.
std::string datablock(const std::string& name, const std::vector<std::vector<double>>& rows);

// Draws `body` (gnuplot commands that plot into the current terminal) into
// `out` (.png or .svg). Throws NumericalError with gnuplot's message if it
// fails, InputError for an unknown extension. With keep_script the script is kept as `out` + ".gp".
void render(const std::filesystem::path& out, const std::string& body, int width = 900, int height = 600,
            bool keep_script = false);

// True when a gnuplot executable is on PATH.
bool gnuplot_available();

// Escapes a string for a gnuplot double-quoted literal.
std::string quote(const std::string& text);

}  // namespace swelldem::report
