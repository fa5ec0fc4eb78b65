// dem/recorder.hpp — what a swelling driver records: curve points on a uniform x grid.
//
// Both drivers record through one Recorder, so their curves sit on the same
// grid: a point whenever x passes the next of curve_points uniformly spaced
// values up to x_end (plus x = 0), or when the driver asks (the quasi-static
// driver after each relaxed increment). It also calls the snapshot and
// progress hooks of the run's options.
#pragma once

#include "swelldem/dem/oedometer.hpp"
#include "swelldem/dem/simulation.hpp"

namespace swelldem::dem {

class Recorder {
 public:
  Recorder(Oedometer& o, RunResult& result, const RunOptions& options);
  double x_end() const { return x_end_; }
  // Called after every swelling step; records when x passed the next grid point (or force = true).
  void after_step(long swelling_step, double t, bool force = false);
  void snapshot(long swelling_step);
  void progress(double fraction) {
    if (options_.progress) options_.progress(o_, fraction);
  }
  void count_unconverged() { ++r_.unconverged_increments; }

 private:
  Oedometer& o_;
  RunResult& r_;
  const RunOptions& options_;
  double x_end_;
  int next_ = 1;
  long last_snapshot_ = -1;
};

}  // namespace swelldem::dem
