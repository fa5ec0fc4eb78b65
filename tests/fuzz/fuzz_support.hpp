// tests/fuzz/fuzz_support.hpp — what every reader's fuzz target checks.
//
// A reader given any bytes returns a result or throws an InputError whose
// message names the file. An InputError without the file name aborts (a
// finding); any other exception is left uncaught, so libFuzzer reports it as
// a crash with the input that caused it. AddressSanitizer and
// UndefinedBehaviorSanitizer (see tests/fuzz/CMakeLists.txt) catch the rest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "swelldem/error.hpp"

namespace swelldem::fuzz {

template <class Read>
int run_one(const std::uint8_t* data, std::size_t size, const std::string& name, Read&& read) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    read(bytes, name);
  } catch (const InputError& e) {
    if (std::string(e.what()).find(name) == std::string::npos) {
      std::fprintf(stderr, "InputError without the file name: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}

}  // namespace swelldem::fuzz
