// fit/cycles.hpp — a compression test whose piston turns back, split into its
// branches and cycles, with the stiffness of each branch.
//
// The paper's cyclic tests halt the piston at first contact, then load, hold
// and unload several times, each loading further than the last; its finding
// is that loading and unloading stiffness stay constant through the cycles.
// A test is split by the direction of its displacement: loading (increasing),
// hold (unchanged within a tolerance of 1e-4 of the travel) and unloading
// (decreasing); a cycle is a loading branch and the hold and unloading that
// follow it. Per branch the stiffness is the least-squares slope of net force
// on displacement over its readings in contact (after the contact, net force
// above the contact threshold), divided by the diameter (N/m², as eq. 2 uses); per hold the
// force lost. The eq. 2 fit itself uses the first loading branch (see
// docs/fit.md for why).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace swelldem::fit {

enum class BranchKind { loading, hold, unloading };

struct Branch {
  BranchKind kind = BranchKind::loading;
  std::size_t begin = 0, end = 0;  // readings [begin, end], end included (shared with the next branch)
};

// Branches of a displacement series in file order. A test that only loads is one loading branch.
std::vector<Branch> split_branches(const std::vector<double>& d);

struct Cycle {
  double loading = std::numeric_limits<double>::quiet_NaN();    // k of the loading branch (N/m²)
  double unloading = std::numeric_limits<double>::quiet_NaN();  // k of the unloading branch (N/m²; NaN: none)
  double relaxation = std::numeric_limits<double>::quiet_NaN(); // force lost during the hold (N; NaN: no hold)
  double relaxation_fraction = std::numeric_limits<double>::quiet_NaN();  // of the force at the hold's start
  double peak_displacement = 0.0;  // m from contact, at the end of loading
  double peak_force = 0.0;         // N (net)
};

// Cycles of a test from its branches: readings d (m from contact) and f (N,
// net of the tare), diameter in m, `level` the net force above which a
// reading is in contact.
std::vector<Cycle> cycles_of(const std::vector<Branch>& branches, const std::vector<double>& d,
                             const std::vector<double>& f, double diameter, double level);

// Whether the loading and unloading stiffness stay constant through the
// cycles of all cyclic tests, within a relative tolerance.
struct CycleSummary {
  std::size_t tests = 0;           // tests with 2 or more cycles
  std::size_t cycles = 0;          // most cycles of one test
  std::vector<double> loading_ratio;    // per cycle: mean over tests of k_load,n / k_load,1
  std::vector<double> unloading_ratio;  // per cycle: mean over tests of k_unload,n / k_unload,1
  double unloading_to_loading = std::numeric_limits<double>::quiet_NaN();  // mean k_unload / k_load
  double tolerance = 0.05;
  bool loading_constant = true, unloading_constant = true;
  bool unloading_differs = false;  // |unloading_to_loading − 1| > tolerance
};
CycleSummary summarise_cycles(const std::vector<std::vector<Cycle>>& per_test, double tolerance);

}  // namespace swelldem::fit
