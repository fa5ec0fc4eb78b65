#include "swelldem/report/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

#include "swelldem/distribute/distribute.hpp"

namespace swelldem::report {

Progress::Progress(std::string label, bool quiet)
    : label_(std::move(label)),
      enabled_(!quiet && distribute::is_root() && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() { finish(); }

void Progress::update(double fraction, const std::string& detail) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = fraction > 1e-6 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\r%s %5.1f%%  %.1fs elapsed, ~%.0fs left  %s\033[K", label_.c_str(), 100.0 * fraction,
               elapsed, eta, detail.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

std::function<void(std::size_t, std::size_t)> Progress::counter(std::string unit) {
  return [this, unit = std::move(unit)](std::size_t done, std::size_t total) {
    update(static_cast<double>(done) / static_cast<double>(total),
           unit.empty() ? fmt::format("{}/{}", done, total) : fmt::format("{}/{} {}", done, total, unit));
  };
}

}  // namespace swelldem::report
