#include "shipped_data.hpp"

#include <filesystem>
#include <system_error>

namespace swelldem::cli {

std::string shipped_data_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "swelldem" / "data";
    if (fs::is_directory(installed / "scenes", ec)) return installed.string();
  }
  return SWELLDEM_DATA_DIR;
}

std::string shipped_data(std::string_view relative) {
  static const std::string dir = shipped_data_dir();
  return relative.empty() ? dir : dir + "/" + std::string(relative);
}

}  // namespace swelldem::cli
