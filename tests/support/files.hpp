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

// True for a whole PNG: its 8-byte signature first and its IEND chunk last (no pixel is looked at).
inline bool is_whole_png(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  static const std::string signature("\x89PNG\r\n\x1a\n", 8);
  static const std::string end("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  return bytes.size() > signature.size() + end.size() && bytes.compare(0, signature.size(), signature) == 0 &&
         bytes.compare(bytes.size() - end.size(), end.size(), end) == 0;
}

}  // namespace swelldem::test
