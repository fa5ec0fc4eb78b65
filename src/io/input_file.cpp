#include "swelldem/io/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem::io {
namespace {

std::string kind_of(std::filesystem::file_type t) {
  using std::filesystem::file_type;
  switch (t) {
    case file_type::directory: return "it is a directory, not a file";
    case file_type::fifo: return "it is a FIFO (named pipe), not a regular file";
    case file_type::socket: return "it is a socket, not a regular file";
    case file_type::block:
    case file_type::character: return "it is a device, not a regular file";
    default: return "it is not a regular file";
  }
}

[[noreturn]] void refuse(const std::filesystem::path& path, std::string_view what, const std::string& problem) {
  throw InputError(Location{path.string(), 0, 0, ""}, fmt::format("cannot open the {}: {}", what, problem));
}

}  // namespace

std::optional<std::string> input_file_problem(const std::filesystem::path& path) {
  if (path.empty()) return "no file name was given";
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);  // follows symbolic links
  if (st.type() == std::filesystem::file_type::not_found) return "the file does not exist";
  if (ec) return fmt::format("its status cannot be read ({})", ec.message());
  if (st.type() != std::filesystem::file_type::regular) return kind_of(st.type());
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return fmt::format("its size cannot be read ({})", ec.message());
  if (size > kMaxInputBytes)
    return fmt::format("it holds {} bytes, more than the {} bytes accepted for an input file", size, kMaxInputBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) return fmt::format("it cannot be opened for reading ({})", std::strerror(errno));
  return std::nullopt;
}

void require_regular_file(const std::filesystem::path& path, std::string_view what) {
  if (const auto problem = input_file_problem(path)) refuse(path, what, *problem);
}

std::string read_input_file(const std::filesystem::path& path, std::string_view what) {
  require_regular_file(path, what);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) refuse(path, what, fmt::format("reading it failed ({})", std::strerror(errno)));
  return bytes;
}

}  // namespace swelldem::io
