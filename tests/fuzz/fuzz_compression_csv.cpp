// libFuzzer target: the compression-test reader (long format and manifests).
// A manifest's relative paths resolve in a scratch folder that holds copies of
// three shipped test files, so fuzzed manifests reach the test-file reader.
#include <filesystem>

#include "fuzz_support.hpp"
#include "swelldem/fit/compression.hpp"

namespace {
std::string manifest_name;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "swelldem-fuzz-compression";
  fs::create_directories(dir);
  for (const char* f : {"w4.05_01.csv", "w7.89_06.csv", "w18.1_10.csv"})
    fs::copy_file(fs::path(SWELLDEM_SOURCE_DIR) / "data/compression/lab_export" / f, dir / f,
                  fs::copy_options::overwrite_existing);
  manifest_name = (dir / "fuzz.csv").string();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return swelldem::fuzz::run_one(data, size, manifest_name, [](const std::string& bytes, const std::string& name) {
    swelldem::fit::parse_compression_csv(bytes, name, {});
  });
}
