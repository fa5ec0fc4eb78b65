#include "swelldem/report/plot.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"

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
  std::string s = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s + "\"";
}

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

void render(const fs::path& out, const std::string& body, int width, int height, bool keep_script) {
  const std::string ext = out.extension().string();
  std::string terminal;
  if (ext == ".png")
    terminal = fmt::format("set terminal pngcairo enhanced size {},{} font 'Sans,11'\n", width, height);
  else if (ext == ".svg")
    terminal = fmt::format("set terminal svg enhanced size {},{} font 'Sans,11'\n", width, height);
  else
    throw InputError(Location{out.string(), 0, 0, ""}, "plots are written as .png or .svg");

  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const fs::path tmp_image = dir / fmt::format(".{}.drawing{}", out.stem().string(), ext);
  const fs::path script = dir / fmt::format(".{}.gp", out.filename().string());
  const std::string text = terminal + fmt::format("set output {}\n", quote(tmp_image.string())) + body +
                           "\nunset output\n";
  io::write_file_atomic(script, text);
  const std::string cmd = fmt::format("gnuplot {} 2>&1", quote(script.string()));
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) throw NumericalError("cannot start gnuplot (is gnuplot installed? scripts/setup.sh installs it)");
  std::string messages;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) messages += buf;
  const int status = ::pclose(pipe);
  std::error_code ec;
  if (status != 0 || !fs::exists(tmp_image)) {
    fs::remove(tmp_image, ec);
    fs::remove(script, ec);
    throw NumericalError(fmt::format("gnuplot failed drawing {}: {}", out.string(), messages));
  }
  fs::rename(tmp_image, out);
  if (keep_script)
    fs::rename(script, fs::path(out.string() + ".gp"));
  else
    fs::remove(script, ec);
}

}  // namespace swelldem::report
