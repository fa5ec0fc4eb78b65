// fit/starts.hpp — starting points for the fit of eq. 2.
//
// Ceres only descends within the basin it starts in, and eq. 2 can have more
// than one (a spurious basin at large γ_k on the shipped data). Since eq. 2
// is linear in k0·β_k and k0·(1 − β_k) for fixed γ_k, a profile scan over γ_k
// with those two solved exactly finds the basins cheaply; the starts are a
// log-linear fit (ln k ≈ ln k0 − γ_k x) and the scan's local minima, best
// first, at most one per basin and none that cannot win.
#pragma once

#include <vector>

#include "swelldem/fit/fit_state.hpp"

namespace swelldem::fit::detail {

// The log-linear start, then up to max_starts − 1 minima of the profile scan.
std::vector<Start> starting_points(const Setup& s, int max_starts);

}  // namespace swelldem::fit::detail
