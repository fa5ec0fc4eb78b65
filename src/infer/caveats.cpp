// What a posterior rests on that its intervals do not show (infer/caveats.hpp).
#include "swelldem/infer/caveats.hpp"

#include <algorithm>

#include "swelldem/infer/summary.hpp"

namespace swelldem::infer {

bool few_packings(const PackingScatter& scatter) { return scatter.dof < kFewPackingDof; }

std::vector<BoxEdge> box_edges(const InferenceResult& r, double fraction) {
  std::vector<BoxEdge> out;
  for (int i = 0; i < r.parameters.dimension(); ++i) {
    const Prior& prior = r.parameters.free[static_cast<std::size_t>(i)];
    double lo = prior.z_lo(), hi = prior.z_hi();
    const auto s = std::find(r.stiffness_index.begin(), r.stiffness_index.end(), i) - r.stiffness_index.begin();
    if (static_cast<std::size_t>(s) < r.stiffness_index.size()) {
      lo = r.box_lo[s];
      hi = r.box_hi[s];
    }
    const std::vector<double> z(r.joint.z.col(i).data(), r.joint.z.col(i).data() + r.joint.z.rows());
    const double z_lo = sample_quantile(z, 0.025), z_median = sample_quantile(z, 0.5), z_hi = sample_quantile(z, 0.975);
    const double near = fraction * (hi - lo);
    BoxEdge e;
    e.name = prior.name;
    e.lo = prior.from_z(lo);
    e.hi = prior.from_z(hi);
    e.median = prior.from_z(z_median);
    e.ci_lo = prior.from_z(z_lo);
    e.ci_hi = prior.from_z(z_hi);
    e.at_lo = z_lo - lo <= near;  // a median at the bound has its interval's end there too
    e.at_hi = hi - z_hi <= near;
    e.lo_is_prior = lo <= prior.z_lo();
    e.hi_is_prior = hi >= prior.z_hi();
    out.push_back(e);
  }
  return out;
}

}  // namespace swelldem::infer
