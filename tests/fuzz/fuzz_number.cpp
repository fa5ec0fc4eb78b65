// libFuzzer target: the one conversion of every number a user gives (io/number.hpp), which every
// numeric option, CSV cell, scene value and --fix passes. Any text gives a value within the
// bounds or a reason, never an exception; a value read back from its canonical text is the same.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "swelldem/io/number.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = swelldem::io;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string why;
  if (const auto v = io::to_real(text, &why)) {
    if (!std::isfinite(*v) || std::fabs(*v) > io::kLargestMagnitude) std::abort();
    if (io::to_real(fmt::format("{}", *v)) != *v) std::abort();  // the canonical text the options pass on
  } else if (why.empty()) {
    std::abort();  // a refusal always says why
  }
  if (const auto i = io::to_integer(text, -1000, 1000); i && (*i < -1000 || *i > 1000)) std::abort();
  if (const auto u = io::to_unsigned(text, std::numeric_limits<std::uint64_t>::max()); u && !text.empty() &&
                                                                                         text.front() == '-')
    std::abort();  // a seed never wraps
  return 0;
}
