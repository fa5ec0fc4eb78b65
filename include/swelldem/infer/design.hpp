// infer/design.hpp — where in parameter space the DEM is run: a space-filling design in a box.
//
// The first DEM runs of an inverse calibration go to a Halton sequence (bases 2, 3, 5, 7, ...)
// over a box of the sampled coordinates z: a low-discrepancy design that fills the box evenly for
// any number of points, so a budget cut short still covers it, and that is the same on every
// machine. The first `skip` points of the sequence are left out (the sequence starts at the
// origin's corner), and a later round can continue where an earlier one stopped.
#pragma once

#include <Eigen/Core>

namespace swelldem::infer {

// The i-th element (i ≥ 1) of the van der Corput sequence in `base`: i's digits mirrored after the point.
double radical_inverse(long i, int base);

// n points (rows) of the Halton sequence from index skip + 1, mapped onto [lo, hi] per coordinate
// (at most 8 coordinates).
Eigen::MatrixXd halton_design(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int n, long skip = 0);

}  // namespace swelldem::infer
