#include "swelldem/io/output.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <random>

#include <fmt/format.h>
#include <openssl/evp.h>

#include "swelldem/error.hpp"

namespace fs = std::filesystem;

namespace swelldem::io {
namespace {
std::string unique_suffix() {
  static std::atomic<unsigned> counter{0};
  return fmt::format("{}-{}", static_cast<long>(::getpid()), counter++);
}
}  // namespace

void write_file_atomic(const fs::path& path, std::string_view content) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::exists(dir)) fs::create_directories(dir);
  const fs::path tmp = dir / fmt::format(".{}.tmp-{}", path.filename().string(), unique_suffix());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(Location{path.string(), 0, 0, ""}, "cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(Location{path.string(), 0, 0, ""}, "write failed (disk full?)");
    }
  }
  fs::rename(tmp, path);
}

std::string sha256_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(Location{path.string(), 0, 0, ""}, "cannot open the file for hashing");
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  std::array<char, 1 << 16> buf{};
  while (in) {
    in.read(buf.data(), buf.size());
    EVP_DigestUpdate(ctx, buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx, md.data(), &len);
  EVP_MD_CTX_free(ctx);
  std::string hex;
  for (unsigned i = 0; i < len; ++i) hex += fmt::format("{:02x}", md[i]);
  return hex;
}

OutputDir::OutputDir(fs::path destination) : destination_(fs::absolute(destination).lexically_normal()) {
  if (destination_.filename().empty()) destination_ = destination_.parent_path();  // "out/" or "."
  const fs::path parent = destination_.parent_path();
  fs::create_directories(parent);
  staging_ = parent / fmt::format(".{}.partial-{}", destination_.filename().string(), unique_suffix());
  fs::create_directories(staging_);
}

OutputDir::~OutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

fs::path OutputDir::path(const std::string& name) const { return staging_ / name; }

void OutputDir::write(const std::string& name, std::string_view content) const {
  write_file_atomic(staging_ / name, content);
}

void OutputDir::commit() {
  if (!fs::exists(destination_)) {
    fs::rename(staging_, destination_);
  } else {
    if (!fs::is_directory(destination_))
      throw InputError(Location{destination_.string(), 0, 0, ""}, "exists and is not a folder");
    for (const auto& entry : fs::directory_iterator(staging_)) {
      const fs::path target = destination_ / entry.path().filename();
      if (fs::is_directory(target) && entry.is_directory()) fs::remove_all(target);
      fs::rename(entry.path(), target);
    }
    fs::remove_all(staging_);
  }
  committed_ = true;
}

}  // namespace swelldem::io
