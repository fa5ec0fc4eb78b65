// fit/beta_choice.hpp — is β_k fitted or fixed: the options, or the data.
//
// Data up to x ≈ 0.18 barely identify β_k, so by default it is fixed at the
// paper's 0.01 unless the data both identify it (the fit with β_k free passes
// every check and leaves a degree of freedom) and reject the fixed value (an
// extra-sum-of-squares F test of the group means below beta_level). Deciding
// by a test of the value, not the width of its interval, keeps β_k fixed on
// narrow data where a tight-looking interval would be chance. The result says
// which model was kept and why (FitResult::beta_choice).
#pragma once

#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"

namespace swelldem::fit::detail {

// The fit with β_k free or fixed as the options say.
FitResult fit_as_given(const CompressionData& data, const FitOptions& options);
// The fit with β_k chosen by the data (options.fixed.beta_k holds the fixed value to test).
FitResult fit_choosing_beta(const CompressionData& data, const FitOptions& options);

}  // namespace swelldem::fit::detail
