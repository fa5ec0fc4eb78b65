// The rate driver: the paper's procedure, x from eq. 3 in the step count.
#include <cmath>

#include "swelldem/dem/drivers.hpp"
#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/recorder.hpp"
#include "swelldem/material.hpp"

namespace swelldem::dem {
namespace {

class RateDriver final : public SwellingDriver {
 public:
  // x = x_max (1 - e^(-s/tau)) (eq. 3) with s the swelling step count and tau set so that
  // x(steps) = x_end_fraction * x_max; the growth hook runs after every step.
  void run(Oedometer& o, Recorder& rec) override {
    const long steps = o.scene.steps;
    const double tau = static_cast<double>(steps) / std::log(1.0 / (1.0 - o.scene.x_end_fraction));
    const GrowthLaw law(o.scene.x_max, tau);
    const double t0 = o.engine.time();
    for (long s = 1; s <= steps; ++s) {
      o.engine.step();
      o.growth.apply(o.engine, law.x(static_cast<double>(s)));  // the growth hook, after each step
      check_guards(o, s % 100 == 0);
      rec.after_step(s, o.engine.time() - t0, s == steps);
      if (s % 1000 == 0) rec.progress(static_cast<double>(s) / static_cast<double>(steps));
    }
  }
};

}  // namespace

std::unique_ptr<SwellingDriver> make_rate_driver() { return std::make_unique<RateDriver>(); }

}  // namespace swelldem::dem
