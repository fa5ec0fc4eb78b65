// tests/support/files.hpp — a file's bytes, for tests that check what a run wrote.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace swelldem::test {

// The whole file, byte for byte ("" when it cannot be opened: the test's own checks then fail).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace swelldem::test
