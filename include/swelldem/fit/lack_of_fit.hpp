// fit/lack_of_fit.hpp — does eq. 2 describe the group means, and does the run stop.
//
// Each group's mean (of the tests the fit used) against the fitted curve, and
// the test of lack of fit built from them (see fit/stiffness_fit.hpp for the
// statistic). The decision whether a caller goes on with a rejected fit is
// made here, once, from the result and its options (accept_lack_of_fit), so
// `fit`, `calibrate` and any other caller stop on the same rule; the message
// is the report's (report::refuse_lack_of_fit).
#pragma once

#include "swelldem/fit/fit_state.hpp"
#include "swelldem/fit/stiffness_fit.hpp"

namespace swelldem::fit {

// True when the lack-of-fit test rejected eq. 2 and the options do not accept it.
bool lack_of_fit_refused(const FitResult& result);

}  // namespace swelldem::fit

namespace swelldem::fit::detail {

// Each group's mean, SE and residual against the curve; RMSE and R² of the group means.
void group_results(const FitState& f, FitResult& res);
// The lack-of-fit test of res.groups (after group_results).
void lack_of_fit(const FitState& f, FitResult& res);

}  // namespace swelldem::fit::detail
