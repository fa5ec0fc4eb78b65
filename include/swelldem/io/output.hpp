// io/output.hpp — results are written whole or not at all.
//
// A failed run must never leave a half-written file or folder that looks like
// a result. Single files go to a temporary sibling and are renamed into place
// (rename is atomic on POSIX). A results folder is staged as a hidden sibling
// folder; commit() moves its files into the destination, and a staging folder
// that was never committed is removed by the destructor.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace swelldem::io {

void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Hex SHA-256 of a file's bytes (OpenSSL), to record which input made a result.
std::string sha256_file(const std::filesystem::path& path);

class OutputDir {
 public:
  explicit OutputDir(std::filesystem::path destination);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Path of a file inside the staging folder (write there, e.g. a plot).
  std::filesystem::path path(const std::string& name) const;
  void write(const std::string& name, std::string_view content) const;
  // Moves every staged file into the destination (created if needed).
  void commit();
  const std::filesystem::path& destination() const { return destination_; }

 private:
  std::filesystem::path destination_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace swelldem::io
