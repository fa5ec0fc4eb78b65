// libFuzzer target: the scene reader (TOML through toml++, then the scene's keys).
#include "fuzz_support.hpp"
#include "swelldem/dem/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return swelldem::fuzz::run_one(data, size, "fuzz_scene.toml", [](const std::string& bytes, const std::string& name) {
    swelldem::dem::parse_scene(bytes, name);
  });
}
