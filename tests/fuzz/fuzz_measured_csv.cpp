// libFuzzer target: the measured oedometer curve reader.
#include "fuzz_support.hpp"
#include "swelldem/compare/compare.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return swelldem::fuzz::run_one(data, size, "fuzz_measured.csv", [](const std::string& bytes, const std::string& name) {
    swelldem::parse_measured_curve(bytes, name);
  });
}
