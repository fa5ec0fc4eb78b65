// io/input_file.hpp — an input path names a regular, readable file, or the run
// is refused before any work starts.
//
// Every command reads its inputs through here, so a directory, a FIFO, a
// device, a missing or unreadable file is refused with one clear message
// naming the path and what the file was meant to be ("a directory as a CSV
// says the file is empty" is the failure this prevents). A FIFO or a device
// is refused because reading it could block or never end; a file larger than
// kMaxInputBytes is refused because no lab file or scene is that large and
// reading it whole would only exhaust memory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace swelldem::io {

inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{1} << 30;  // 1 GiB

// What keeps `path` from being read as an input file ("the file does not
// exist", "it is a directory, not a file", ...), or nullopt when it can be read.
std::optional<std::string> input_file_problem(const std::filesystem::path& path);

// Throws InputError "PATH: cannot open the WHAT: PROBLEM" when
// input_file_problem() finds one. `what` names the file's role: "scene file",
// "compression-test CSV".
void require_regular_file(const std::filesystem::path& path, std::string_view what);

// The bytes of an input file, after require_regular_file(); a read error is
// refused the same way.
std::string read_input_file(const std::filesystem::path& path, std::string_view what);

}  // namespace swelldem::io
