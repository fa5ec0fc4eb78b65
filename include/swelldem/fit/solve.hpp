// fit/solve.hpp — the Ceres problems of the stiffness fit and their solution.
//
// Stage 2 of the paper (eq. 2 against the group means, or the single tests
// under a robust loss), solved from every starting point, the converged start
// of least cost kept; then, in global mode, all window points with one random
// effect per test, started from the two-stage solution and solved with Schur
// elimination of the random effects. A solve that converges from no start is
// a NumericalError naming what to try. Each stage leaves its parameters in
// FitState::p and its problem in the state for the covariance.
#pragma once

#include "swelldem/fit/fit_state.hpp"

namespace swelldem::fit::detail {

// Eq. 2 against the group means (or the single tests with a robust loss).
void build_two_stage_problem(FitState& f);
// Solves the two-stage problem from every starting point; the best converged one is left in f.p.
void multistart(FitState& f, SolverReport& report);
// Global mode: measurement noise, random-effect scales, the problem of all points and its solve.
void fit_global(FitState& f, FitResult& res);
// Robust weight of each test (1 without a loss, 0 when left out).
void robust_test_weights(FitState& f);
// The weight a loss gives a residual r (1 without a loss).
double robust_weight(const ceres::LossFunction* loss, double r);

}  // namespace swelldem::fit::detail
