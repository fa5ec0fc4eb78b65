#include "swelldem/dem/recorder.hpp"

namespace swelldem::dem {

Recorder::Recorder(Oedometer& o, RunResult& result, const RunOptions& options)
    : o_(o), r_(result), options_(options), x_end_(o.scene.x_end_fraction * o.scene.x_max) {}

void Recorder::after_step(long swelling_step, double t, bool force) {
  const double x = o_.growth.x();
  const int n = o_.scene.curve_points;
  if (options_.snapshot_every > 0 && swelling_step % options_.snapshot_every == 0) snapshot(swelling_step);
  auto passed = [&] { return next_ <= n && x >= x_end_ * static_cast<double>(next_) / static_cast<double>(n) * (1.0 - 1e-12); };
  if (!passed() && !force) return;
  while (passed()) ++next_;
  const Measures m = o_.engine.measure();
  const double h = o_.engine.plate().y;
  r_.curve.push_back(CurvePoint{swelling_step, t, x, h, (h - o_.h0) / o_.h0, m.kinetic_energy, m.unbalanced_force,
                                m.max_overlap_ratio, m.coordination});
}

void Recorder::snapshot(long swelling_step) {
  if (!options_.snapshot || swelling_step == last_snapshot_) return;
  last_snapshot_ = swelling_step;
  options_.snapshot(o_.engine, swelling_step, o_.growth.x());
}

}  // namespace swelldem::dem
