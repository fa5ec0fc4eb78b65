// infer/caveats.hpp — what a posterior rests on that its intervals do not show.
//
// Two conditions make an inference's intervals say less than they seem to, and both are visible
// only after the run:
// - The packing scatter Σ rests on few independent packings. Its effective degrees of freedom ν
//   (packing_scatter.hpp) are about m − 1 when the design points share their m packings' deviations;
//   a variance estimated from ν degrees of freedom has a relative sd of √(2/ν), so with m = 4 the
//   scatter (and with it the width of every interval) may be off by a factor of two, and four
//   packings that happen to agree give a confident posterior that misses the truth. The check
//   flags ν below kFewPackingDof (fewer than about 8 independent packings).
// - The posterior sits on an edge of the box it is sampled in (the design box for the model's
//   parameters, the prior's range for tau): its median or 95 % interval within kEdgeFraction of the
//   box's width from a bound, in the sampled coordinate z. The result there is the box's, not the
//   data's: the likelihood would have carried the posterior further.
// The check reports; what to do about it (options to widen the box or add packings) is the caller's
// to say, in the words of its interface.
#pragma once

#include <string>
#include <vector>

#include "swelldem/infer/inference.hpp"

namespace swelldem::infer {

constexpr double kFewPackingDof = 7.0;   // ν below this: fewer than about 8 independent packings
constexpr double kEdgeFraction = 0.02;   // of the box's width in z

// The scatter of one curve rests on fewer than kFewPackingDof effective degrees of freedom.
bool few_packings(const PackingScatter& scatter);

struct BoxEdge {
  std::string name;
  double lo = 0, hi = 0;                 // the box, in the parameter's value (SI)
  double median = 0, ci_lo = 0, ci_hi = 0;  // the posterior's, in the value
  bool at_lo = false, at_hi = false;     // the posterior sits on that bound
  bool lo_is_prior = false, hi_is_prior = false;  // the bound is the prior's own
  bool at_edge() const { return at_lo || at_hi; }
};

// One per free parameter of r.parameters, in their order, from the joint posterior's samples.
std::vector<BoxEdge> box_edges(const InferenceResult& r, double fraction = kEdgeFraction);

}  // namespace swelldem::infer
