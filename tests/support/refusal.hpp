// tests/support/refusal.hpp — expects a call to be refused: an InputError whose message holds
// every given fragment (the file, line and column, what was expected). Any other outcome, the
// call returning or another exception, fails the test.
#pragma once

#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace swelldem::test {

// Runs `f`, expects an InputError whose message contains every fragment.
template <class F>
void expect_refusal(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const auto& frag : fragments) EXPECT_NE(what.find(frag), std::string::npos) << "'" << frag << "' not in: " << what;
  }
}

}  // namespace swelldem::test
