// io/output.hpp — results are written whole, never over an input, or not at all.
//
// Every command writes its results through OutputDir (a results folder) or
// OutputFile (one file). The rules, for a user in README.md ("Output
// folders") and docs/outputs.md:
//
// - Staged, then moved whole. A folder is written into a temporary folder
//   beside the target, `.NAME.swelldem-partial-PID-N`, and moved into place
//   when the run has succeeded: one rename for a new target; an existing one
//   is swapped with it by renameat2(RENAME_EXCHANGE) and the old one is then
//   removed. When only the target is writable (not its parent), or the target
//   is the current folder (`--out .`), the temporary folder is made inside the
//   target and its files are moved in at the end (several renames, done while
//   interrupts wait). A file is staged the same way and renamed over the target.
// - One run per folder. After a run the target holds exactly that run's files,
//   listed in its `.swelldem-files`. An existing target is replaced whole if it
//   is empty or holds nothing but files that list names (an earlier run);
//   any other folder is refused: swelldem never deletes what it did not write.
// - Inputs are never touched. A target that is an input, or that holds one at
//   any depth, is refused before any work; paths are compared resolved
//   (symbolic links and `..` followed; a file target also by inode).
// - One run at a time per target: the lock file `.NAME.swelldem-lock` beside
//   it (inside it when staging inside), held from the claim to the end; a
//   second run into the same target fails at once, naming the first one's pid.
// - Interrupted (SIGINT, SIGTERM, SIGHUP, with io::install_interrupt_cleanup):
//   the temporary folder and the lock file are removed. Killed (SIGKILL): they
//   stay under those names, and the next run into the same target removes them.
//
// Refusals are InputError (exit 2) and name the target as given.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "swelldem/error.hpp"

namespace swelldem::io {

// A file that could not be written whole (a full disk, a name too long, no permission): bad input
// (exit 2) naming the file and the system's reason.
class WriteError : public InputError {
 public:
  WriteError(const std::filesystem::path& path, std::error_code code, const std::string& reason = "");
  const std::error_code& code() const { return code_; }

 private:
  std::error_code code_;
};

// Writes a file whole: a temporary sibling, created new (never through a
// symbolic link), written, closed and renamed into place (atomic on POSIX).
// Every write and the close are checked: a short write or a full disk throws
// WriteError and leaves nothing. The folder must exist. The one writer of
// every output: OutputDir and OutputFile write through it and add the rules above.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Hex SHA-256 of a regular file's bytes (OpenSSL), to record which input made
// a result. Anything but a readable regular file is refused (InputError).
std::string sha256_file(const std::filesystem::path& path);
// Hex SHA-256 of bytes already read (the same value sha256_file gives for a file of
// these bytes): a reader that parsed a file hashes what it parsed.
std::string sha256_bytes(std::string_view bytes);

// The name of the list of a results folder's files, written last by commit().
inline constexpr const char* kManifestName = ".swelldem-files";
// The file that marks a results folder as incomplete (a run stopped by a stability guard).
inline constexpr const char* kIncompleteName = "INCOMPLETE";

enum class TargetKind { folder, file };

// A target reserved by this process: the refusals above are checked, the
// lock is taken and an interrupted earlier run's leftovers are removed. An
// OutputDir or OutputFile makes its own claim, or joins one that this process
// already holds for the same target: a command that writes its results only
// at the end of a long computation claims the target first, so that a
// second run into it is refused before any work.
class OutputClaim {
 public:
  OutputClaim(const std::filesystem::path& target, TargetKind kind,
              const std::vector<std::filesystem::path>& inputs = {});
  const std::filesystem::path& target() const;  // resolved, absolute
  struct State;

 private:
  std::shared_ptr<State> state_;
  friend class OutputDir;
  friend class OutputFile;
};

class OutputDir {
 public:
  explicit OutputDir(const std::filesystem::path& destination, const std::vector<std::filesystem::path>& inputs = {});
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Path of a file inside the staging folder (write there, e.g. a plot).
  std::filesystem::path path(const std::string& name) const;
  void write(const std::string& name, std::string_view content) const;
  // Moves the staged folder into place whole (see above).
  void commit();
  // True when the target holds an earlier complete run: a results folder whose list names no
  // kIncompleteName. An incomplete run never replaces one (the caller then does not commit).
  bool target_holds_complete_run() const;
  const std::filesystem::path& destination() const;

 private:
  std::shared_ptr<OutputClaim::State> claim_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

class OutputFile {
 public:
  explicit OutputFile(const std::filesystem::path& destination, const std::vector<std::filesystem::path>& inputs = {});
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Where to write the file (or draw the plot) before commit().
  std::filesystem::path path() const;
  void write(std::string_view content) const;
  // Renames the staged file over the destination.
  void commit();
  const std::filesystem::path& destination() const;

 private:
  std::shared_ptr<OutputClaim::State> claim_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace swelldem::io
