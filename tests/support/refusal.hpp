// tests/support/refusal.hpp — expects a call to be refused: an InputError whose message holds
// every given fragment (the file, line and column, what was expected). Any other outcome, the
// call returning or another exception, fails the test. The message is handed back for checks a
// fragment cannot make (where it starts); a caller's SCOPED_TRACE names the input in a failure.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace swelldem::test {

// Runs `f`, expects an InputError whose message contains every fragment. Returns the message,
// or nothing when `f` was not refused (that failure already added).
template <class F>
std::optional<std::string> expect_refusal(F&& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const auto& frag : fragments) EXPECT_NE(what.find(frag), std::string::npos) << "'" << frag << "' not in: " << what;
    return what;
  }
  return std::nullopt;
}

}  // namespace swelldem::test
