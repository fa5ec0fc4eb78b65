// The quasi-static driver: x in increments, each followed by a relaxation.
#include <algorithm>
#include <cmath>

#include "swelldem/dem/drivers.hpp"
#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/recorder.hpp"

namespace swelldem::dem {
namespace {

// The growth cap: the part of an x increment dx from x whose radius growth (eq. 1) stays below
// qs_max_growth x the current mean contact overlap (all of dx when nothing swells or nothing
// touches). Larger increments jolt the packing: the growth, not the load, would set the overlaps.
double capped_increment(const Oedometer& o, double x, double dx) {
  const ContactStats& cs = o.engine.stats();
  const double mean_overlap = cs.sum_radius > 0 ? cs.sum_overlap / cs.sum_radius : 0.0;  // mean delta / mean r
  const SwellingLaw& swelling = o.growth.swelling();
  if (swelling.alpha_r > 0 && mean_overlap > 0)
    return std::min(dx, swelling.dx_for_dlnr(o.scene.qs_max_growth * mean_overlap, x));
  return dx;
}

class QuasiStaticDriver final : public SwellingDriver {
 public:
  // Each increment of x is split so that the radius growth of each part stays below the cap, each
  // part followed by a relaxation to qs_tolerance. With qs_curve_tolerance = 0 the increments are
  // x_end / curve_points; with qs_curve_tolerance > 0 they adapt: the deviation of dh/h0 from the
  // straight-line extrapolation of the last two points (~ curvature dx^2) is kept near that value,
  // so the steps are large where the curve is straight and small near the peak, between dx0/16
  // and 4 dx0 (dx0 = x_end / curve_points).
  void run(Oedometer& o, Recorder& rec) override {
    const double x_end = rec.x_end(), dx0 = x_end / static_cast<double>(o.scene.curve_points);
    const double t0 = o.engine.time();
    // The relaxations' damping is numerical (only the relaxed states are recorded); the
    // preparation keeps the scene's local_damping, so the packing is the same either way.
    const double scene_damping = o.engine.local_damping();
    if (o.scene.qs_local_damping >= 0) o.engine.set_local_damping(o.scene.qs_local_damping);
    long s = 0;
    double x = 0.0, dx = dx0;
    double xa = 0.0, ya = 0.0, xb = 0.0, yb = 0.0;  // the last two points (x, dh/h0)
    int points = 1;
    while (x < x_end * (1.0 - 1e-12)) {
      const double x_new = std::min(x_end, x + dx);
      s += increment(o, rec, x, x_new);
      rec.after_step(s, o.engine.time() - t0, true);
      const double y = (o.engine.plate().y - o.h0) / o.h0;
      if (o.scene.qs_curve_tolerance > 0.0 && points >= 2) dx = adapted(o.scene.qs_curve_tolerance, dx, dx0, xa, ya, xb, yb, x_new, y);
      xa = xb;
      ya = yb;
      xb = x_new;
      yb = y;
      ++points;
      x = x_new;
      rec.progress(x / x_end);
    }
    o.engine.set_local_damping(scene_damping);
  }

 private:
  // From x to x_new in capped parts, each relaxed. Returns the steps. Each part's relaxation also
  // waits for the plate to stop (relax(), PlateRest), its travel measured against at least the rise
  // the whole increment's growth would give the column were it only scaled (h dr/r, eq. 1), so a
  // part whose swelling and softening nearly cancel is not held to a bound far below the curve's
  // step between two points.
  static long increment(Oedometer& o, Recorder& rec, double x, double x_new) {
    const double x_end = rec.x_end();
    const SwellingLaw& swelling = o.growth.swelling();
    const double scaled_rise = o.engine.plate().y * std::log(swelling.radius(1.0, x_new) / swelling.radius(1.0, x));
    const PlateRest plate_rest{true, scaled_rise};
    long steps = 0;
    for (double xs = x; xs < x_new;) {
      const double part = capped_increment(o, xs, x_new - xs);
      xs = (x_new - xs - part < 1e-12 * x_end) ? x_new : xs + part;
      o.growth.apply(o.engine, xs);
      long local = 0;
      const RelaxResult r = relax(
          o.engine, o.scene.qs_tolerance, o.scene.qs_max_steps,
          [&] {
            ++local;
            check_guards(o, local % 100 == 0);
          },
          o.scene.qs_check_every, 0, plate_rest);
      steps += r.steps;
      if (!r.converged) rec.count_unconverged();
    }
    return steps;
  }

  // The next increment from the deviation of y at x_new from the line through the last two points.
  static double adapted(double tol, double dx, double dx0, double xa, double ya, double xb, double yb, double x_new,
                        double y) {
    const double predicted = yb + (yb - ya) / (xb - xa) * (x_new - xb);
    const double err = std::abs(y - predicted);
    const double factor = err > 0.0 ? std::clamp(std::sqrt(tol / err), 0.5, 2.0) : 2.0;
    return std::clamp(dx * factor, dx0 / 16.0, 4.0 * dx0);
  }
};

}  // namespace

std::unique_ptr<SwellingDriver> make_quasi_static_driver() { return std::make_unique<QuasiStaticDriver>(); }

}  // namespace swelldem::dem
