// report/progress.hpp — a progress line for long runs.
//
// Shown only when stderr is a terminal and the user did not ask for --quiet,
// so logs and pipes stay clean, and only by MPI rank 0. Updates are rate-limited (10 per second), so
// calling update() from a hot loop's outer level costs nothing measurable.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace swelldem::report {

class Progress {
 public:
  Progress(std::string label, bool quiet);
  ~Progress();
  // fraction in [0, 1]; `detail` is appended to the line.
  void update(double fraction, const std::string& detail = "");
  void finish();
  // A callback for a workflow's progress (done of total): updates this line with "done/total UNIT".
  // The callback refers to this object, which must outlive the run.
  std::function<void(std::size_t done, std::size_t total)> counter(std::string unit = "");
  bool enabled() const { return enabled_; }

 private:
  std::string label_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace swelldem::report
