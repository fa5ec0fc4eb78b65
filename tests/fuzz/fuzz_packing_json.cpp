// libFuzzer target: the stored packing reader (JSON through nlohmann-json, then
// every key, array length, value and index of a prepared packing).
#include "fuzz_support.hpp"
#include "swelldem/dem/packing_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return swelldem::fuzz::run_one(data, size, "fuzz_packing.json", [](const std::string& bytes, const std::string& name) {
    swelldem::dem::parse_packing(bytes, name);
  });
}
