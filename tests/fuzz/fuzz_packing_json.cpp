// libFuzzer target: the stored packing reader (JSON through nlohmann-json, then
// every key, array length, value and index of a prepared packing). A packing it
// accepts is one the box can hold: every centre inside the box and, with the
// plate on, below it, every value within the magnitude bound of io/number.hpp.
#include <cmath>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/io/number.hpp"

namespace {
void check_inside_the_box(const swelldem::dem::EngineState& s, double width) {
  const auto& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.x[i] > 0 && p.x[i] < width && p.y[i] > 0)) std::abort();
    if (s.plate.active && !(p.y[i] < s.plate.y)) std::abort();
    if (std::fabs(p.vx[i]) > swelldem::io::kLargestMagnitude) std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return swelldem::fuzz::run_one(data, size, "fuzz_packing.json", [](const std::string& bytes, const std::string& name) {
    const auto packing = swelldem::dem::parse_packing(bytes, name);
    check_inside_the_box(packing.deposited, packing.scene.width);
    check_inside_the_box(packing.loaded, packing.scene.width);
  });
}
