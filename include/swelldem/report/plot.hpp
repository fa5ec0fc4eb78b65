// report/plot.hpp — figures through gnuplot.
//
// Every plot is one gnuplot script with its data inline (datablocks), so a
// figure never depends on side files and the script can be kept next to the
// image for a user to restyle. The terminal (pngcairo or svg) follows the
// output file's extension. gnuplot is started without a shell (io/spawn.hpp)
// with the script's file as its one argument; a path inside the script is a
// quoted gnuplot literal (quote()). The image is drawn to a temporary name,
// checked whole (gnuplot's exit status, and a PNG's final IEND chunk or an
// SVG's closing tag: a full disk cuts a drawing short without an error from
// gnuplot) and only then renamed, like every other output.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace swelldem::report {

// A named inline data block: `$name << EOD ... EOD`, one row per line.
std::string datablock(const std::string& name, const std::vector<std::vector<double>>& rows);

// Draws `body` (gnuplot commands that plot into the current terminal) into
// `out` (.png or .svg). Throws NumericalError with gnuplot's message if it
// fails, io::WriteError (exit 2) when its image is incomplete, InputError for
// an unknown extension. With keep_script the script is kept as `out` + ".gp".
void render(const std::filesystem::path& out, const std::string& body, int width = 900, int height = 600,
            bool keep_script = false);

// True when a gnuplot executable is on PATH (searched as execvp does; no shell).
bool gnuplot_available();

// A gnuplot string literal of `text`, byte for byte: single-quoted (gnuplot substitutes no
// backtick command and no @macro there; a quote is doubled) and a newline joined in as "\n".
std::string quote(const std::string& text);

}  // namespace swelldem::report
