// fit/test_flags.hpp — each test against the fitted curve and against its group.
//
// A test is flagged for a low R² in its window (a brittle break) or as an
// outlier against the other tests of its water content: a robust z from the
// group's median and Rousseeuw–Croux Qn scatter, not a residual against the
// curve, so a misfit of eq. 2 flags no test. In global mode also each test's
// random effect and the mean robust weight of its window points.
#pragma once

#include <string>

#include "swelldem/fit/fit_state.hpp"

namespace swelldem::fit {

// The brittle tests (fit_state.hpp's rule) in words, which broke where and by
// which rule: "w4.05_03 at 14.2 um from contact (force drop below 90 % of its
// peak), w7.89_05 (window R2 0.912 < 0.95)"; "" when none is.
std::string brittle_tests_text(const CompressionData& data, double min_r2);

}  // namespace swelldem::fit

namespace swelldem::fit::detail {

// Per-test results, flags and flag scales into res.tests, res.groups and res.flagged_tests.
void test_results(const FitState& f, FitResult& res);

}  // namespace swelldem::fit::detail
