#include "swelldem/fit/test_curve.hpp"

#include <cmath>

#include <fmt/format.h>

namespace swelldem::fit {
namespace {

// Below the tare by more than this many noise sd is no noise: the noise sd
// comes from few readings (±30 % with 10) and a cyclic test has hundreds of
// readings at zero force, so the band is wider than the contact threshold.
constexpr double kNegativeBand = 10.0;

Location at_reading(Location where, const CompressionTest& t, std::size_t j) {
  where.line = j < t.raw_line.size() ? t.raw_line[j] : 0;
  return where;
}

// Negative forces: data within the noise of a known tare, refused beyond it or
// when there is no tare to judge by.
void check_negative(const CompressionTest& t, const CompressionOptions& o, const Location& force_column) {
  const Contact& c = t.contact;
  for (std::size_t j = 0; j < t.raw_force.size(); ++j) {
    const double f = t.raw_force[j];
    if (!c.found && f < 0.0)
      throw InputError(at_reading(force_column, t, j),
                       fmt::format("force {:g} N of test '{}' is negative, and the test has no readings before contact "
                                   "to measure the load cell's tare and noise by (at least {} readings in the noise "
                                   "are needed; --contact {})",
                                   f, t.id, o.contact.min_baseline, to_string(o.contact.rule)));
    if (c.found && f - c.tare < -kNegativeBand * c.noise)
      throw InputError(at_reading(force_column, t, j),
                       fmt::format("force {:g} N of test '{}' is below the tare {:g} N by {:.1f} noise sd (noise {:.3g} "
                                   "N from the readings before contact): a force curve negative beyond the noise "
                                   "(a reversed load cell sign, or a tare that drifted)",
                                   f, t.id, c.tare, (c.tare - f) / c.noise, c.noise));
  }
}

void check_leaves_noise(const CompressionTest& t, const CompressionOptions& o, const Location& force_column) {
  const Contact& c = t.contact;
  if (!c.found || (c.onset > 0 && c.onset < t.raw_force.size())) return;
  throw InputError(at_reading(force_column, t, 0),
                   fmt::format("test '{}' never rises out of the load cell's noise (tare {:g} N, noise sd {:.3g} N; "
                               "contact needs {} readings in a row above tare + {:g} sd): the piston did not reach the "
                               "particle, or the force column is not the load",
                               t.id, c.tare, c.noise, 3, o.contact.threshold));
}

}  // namespace

void prepare_test_curve(CompressionTest& t, const CompressionOptions& o, const Location& force_column) {
  if (t.raw_displacement.empty()) {  // first preparation: what was read is the raw record
    t.raw_displacement = t.displacement;
    t.raw_force = t.force;
    t.raw_line = t.line;
  }
  const auto& d = t.raw_displacement;
  const auto& f = t.raw_force;
  t.branches = split_branches(d);
  const std::size_t n_first = t.branches.front().end + 1;
  t.contact = find_contact(d, f, n_first, o.window, o.contact);
  check_leaves_noise(t, o, force_column);
  check_negative(t, o, force_column);
  t.brittle_break = find_break(d, f, n_first, o.window, t.contact);
  t.brittle_break.ends_window = t.brittle_break.found && o.contact.end_at_break;
  const std::size_t end = t.brittle_break.found && o.contact.end_at_break ? t.brittle_break.last + 1 : n_first;
  t.displacement.clear();
  t.force.clear();
  t.line.clear();
  for (std::size_t j = 0; j < end; ++j) {
    t.displacement.push_back(d[j] - t.contact.displacement);
    t.force.push_back(f[j] - t.contact.tare);
    t.line.push_back(j < t.raw_line.size() ? t.raw_line[j] : 0);
  }
}

void measure_cycles(CompressionTest& t, const CompressionOptions& o) {
  const auto& d = t.raw_displacement;
  const auto& f = t.raw_force;
  const std::size_t n_first = t.branches.front().end + 1;
  t.cycles.clear();
  if (t.branches.size() > 1) {
    std::vector<double> dz, fz;
    for (std::size_t j = 0; j < d.size(); ++j) {
      dz.push_back(d[j] - t.contact.displacement);
      fz.push_back(f[j] - t.contact.tare);
    }
    const double noise = t.contact.found ? t.contact.noise : difference_noise(f, 0, n_first);
    t.cycles = cycles_of(t.branches, dz, fz, t.diameter, o.contact.threshold * noise);
  }
}

}  // namespace swelldem::fit
