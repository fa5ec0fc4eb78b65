#include "swelldem/report/plot.hpp"

#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/io/spawn.hpp"

namespace fs = std::filesystem;

namespace swelldem::report {

std::string datablock(const std::string& name, const std::vector<std::vector<double>>& rows) {
  std::string s = fmt::format("${} << EOD\n", name);
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) s += fmt::format("{}{:.10g}", i ? " " : "", r[i]);
    s += '\n';
  }
  s += "EOD\n";
  return s;
}

std::string quote(const std::string& text) {
  std::string s = "'";
  for (char c : text) {
    if (c == '\'')
      s += "''";
    else if (c == '\n')
      s += "'.\"\\n\".'";
    else
      s += c;
  }
  return s + "'";
}

bool gnuplot_available() { return !io::find_program("gnuplot").empty(); }

namespace {

std::string terminal_for(const fs::path& out, int width, int height) {
  const std::string ext = out.extension().string();
  if (ext == ".png") return fmt::format("set terminal pngcairo enhanced size {},{} font 'Sans,11'\n", width, height);
  if (ext == ".svg") return fmt::format("set terminal svg enhanced size {},{} font 'Sans,11'\n", width, height);
  throw InputError(Location{out.filename().string(), 0, 0, ""}, "plots are written as .png or .svg");
}

// True when the image is whole: a PNG ends with its IEND chunk, an SVG with its closing tag. A
// drawing cut short (a full disk, a file size limit) is not, even when gnuplot exits with 0.
bool image_is_whole(const fs::path& image) {
  std::ifstream in(image, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::string png_signature("\x89PNG\r\n\x1a\n", 8);
  static const std::string png_end("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  auto ends_with = [&](const std::string& tail) {
    return bytes.size() >= tail.size() && bytes.compare(bytes.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (image.extension() == ".png") return bytes.rfind(png_signature, 0) == 0 && ends_with(png_end);
  const auto close = bytes.rfind("</svg>");
  return close != std::string::npos && bytes.find_first_not_of(" \n\r\t", close + 6) == std::string::npos;
}

}  // namespace

void render(const fs::path& out, const std::string& body, int width, int height, bool keep_script) {
  const std::string terminal = terminal_for(out, width, height);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const fs::path tmp_image = dir / fmt::format(".{}.drawing{}", out.stem().string(), out.extension().string());
  const fs::path script = dir / fmt::format(".{}.gp", out.filename().string());
  const std::string text =
      terminal + fmt::format("set output {}\n", quote(tmp_image.string())) + body + "\nunset output\n";
  io::write_file_atomic(script, text);
  const io::ProgramResult gnuplot = io::run_program("gnuplot", {script.string()});
  std::error_code ec;
  if (!gnuplot.succeeded() || !image_is_whole(tmp_image)) {
    fs::remove(tmp_image, ec);
    fs::remove(script, ec);
    if (!gnuplot.started) throw NumericalError("cannot start gnuplot (is gnuplot installed? scripts/setup.sh installs it)");
    if (gnuplot.succeeded())
      throw io::WriteError(out.filename(), std::make_error_code(std::errc::io_error),
                           "gnuplot's image is incomplete (a full disk or a file size limit cuts a drawing short)");
    throw NumericalError(fmt::format("gnuplot failed drawing {}: {}", out.filename().string(), gnuplot.output));
  }
  fs::rename(tmp_image, out);
  if (keep_script)
    fs::rename(script, fs::path(out.string() + ".gp"));
  else
    fs::remove(script, ec);
}

}  // namespace swelldem::report
