#include "swelldem/fit/contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/fisher_f.hpp>
#include <fmt/format.h>

#include "swelldem/error.hpp"

namespace swelldem::fit {
namespace {

constexpr double kMadToSd = 1.4826;
constexpr double kBaselineFraction = 0.02;  // candidate pre-contact readings: below 2 % of the peak rise
constexpr std::size_t kOnsetRun = 3;        // readings in a row out of the noise make the onset

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Tare (median) and noise (robust sd) of readings [0, m); the noise is floored
// at the finest step between readings, so a quantised, constant baseline does
// not make every later reading "out of the noise" by an infinite margin.
void baseline_of(const std::vector<double>& f, std::size_t m, double peak, Contact& c) {
  std::vector<double> v(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(m));
  c.tare = median(v);
  std::vector<double> dev;
  double step = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    dev.push_back(std::abs(f[j] - c.tare));
    if (j > 0 && f[j] != f[j - 1]) step = step == 0.0 ? std::abs(f[j] - f[j - 1]) : std::min(step, std::abs(f[j] - f[j - 1]));
  }
  const double floor = step > 0.0 ? step : 1e-6 * std::abs(peak);
  c.noise = std::max(kMadToSd * median(dev), floor);
  c.baseline = m;
}

// First index where kOnsetRun readings in a row (or all that are left) exceed
// tare + threshold · noise; n when there is none.
std::size_t onset_of(const std::vector<double>& f, std::size_t n, const Contact& c, double threshold) {
  const double level = c.tare + threshold * c.noise;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t run = 0;
    while (i + run < n && run < kOnsetRun && f[i + run] > level) ++run;
    if (run == kOnsetRun || (run > 0 && i + run == n)) return i;
  }
  return n;
}

// Toe compensation: where the least-squares line of net force on
// displacement over the initial loading branch [onset, onset + window] (up to
// a break, as find_break() sees one), extended, meets zero force; NaN
// when the branch does not rise.
double toe_intercept(const std::vector<double>& d, const std::vector<double>& f, std::size_t n, double window,
                     const Contact& c) {
  double sd = 0, sf = 0, sdd = 0, sdf = 0, k = 0, top = 0;
  for (std::size_t j = c.onset; j < n && d[j] <= d[c.onset] + window; ++j) {
    const double fj = f[j] - c.tare;
    if (fj < 0.9 * top && top - fj > 10.0 * c.noise) break;  // the branch ends at a break
    top = std::max(top, fj);
    sd += d[j], sf += fj, sdd += d[j] * d[j], sdf += d[j] * fj, k += 1;
  }
  const double sxx = sdd - sd * sd / k, sxy = sdf - sd * sf / k;
  if (k < 2 || !(sxx > 0) || !(sxy > 0)) return std::numeric_limits<double>::quiet_NaN();
  return sd / k - (sf / k) / (sxy / sxx);
}

// A curve that never rises: its peak stays within `threshold` noise sd (from
// the successive differences) of its median, and the least-squares line
// through all its readings rises over the travel by no more than `threshold`
// sd of the readings about it (the first test alone misses a weak rise in
// strong noise, the second alone a rise undone by a break).
bool never_rises(const std::vector<double>& d, const std::vector<double>& f, std::size_t n, double threshold) {
  const double peak = *std::max_element(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n));
  const double middle = median(std::vector<double>(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n)));
  if (peak - middle > threshold * difference_noise(f, 0, n)) return false;
  double k = 0, sd = 0, sf = 0, sdd = 0, sdf = 0, sff = 0;
  for (std::size_t j = 0; j < n; ++j) k += 1, sd += d[j], sf += f[j], sdd += d[j] * d[j], sdf += d[j] * f[j], sff += f[j] * f[j];
  const double sxx = sdd - sd * sd / k, sxy = sdf - sd * sf / k, syy = sff - sf * sf / k;
  if (!(sxx > 0)) return true;
  const double slope = sxy / sxx;
  const double residual_sd = std::sqrt(std::max(0.0, syy - slope * sxy) / std::max(1.0, k - 2));
  return slope * std::sqrt(sxx * 12.0 / k) <= threshold * residual_sd;  // the line's rise over the travel
}

// Evidence for the contact: over the readings up to the window's end (or a break), the
// model "tare, then a line from the contact" must fit significantly better
// than the file read as written, a line through its zero (extra-sum-of-squares
// F test of 2 extra parameters at p < 0.001). A file that starts at contact
// with a weak rise in strong noise (its first readings look like air) is thus
// read as written.
bool contact_is_evidenced(const std::vector<double>& d, const std::vector<double>& f, std::size_t n, double window,
                          const Contact& c) {
  double sdd0 = 0, sfd0 = 0, sff0 = 0, sdd = 0, sfd = 0, sff = 0, k = 0, top = 0;
  for (std::size_t j = 0; j < n && d[j] - c.displacement <= window; ++j) {
    if (d[j] > c.displacement) {  // after the contact: up to a break
      if (f[j] - c.tare < 0.9 * top && top - (f[j] - c.tare) > 10.0 * c.noise) break;
      top = std::max(top, f[j] - c.tare);
    }
    const double x = d[j], y = f[j];
    sdd0 += x * x, sfd0 += x * y, sff0 += y * y;
    const double dx = std::max(0.0, d[j] - c.displacement), dy = f[j] - c.tare;
    sdd += dx * dx, sfd += dx * dy, sff += dy * dy;
    k += 1;
  }
  if (k < 5 || !(sdd0 > 0) || !(sdd > 0)) return false;
  const double ss_origin = std::max(0.0, sff0 - sfd0 * sfd0 / sdd0), ss_contact = std::max(0.0, sff - sfd * sfd / sdd);
  if (!(ss_contact > 0)) return ss_origin > 0;
  const double F = ((ss_origin - ss_contact) / 2.0) / (ss_contact / (k - 3.0));
  const boost::math::fisher_f_distribution<double> dist(2.0, k - 3.0);
  return F > boost::math::quantile(boost::math::complement(dist, 1e-3));
}

}  // namespace

std::string to_string(ContactRule r) {
  return r == ContactRule::toe ? "toe" : r == ContactRule::onset ? "onset" : "off";
}

ContactRule parse_contact_rule(const std::string& s) {
  if (s == "toe") return ContactRule::toe;
  if (s == "onset") return ContactRule::onset;
  if (s == "off") return ContactRule::off;
  throw InputError(fmt::format("unknown contact rule '{}': expected toe, onset or off", s));
}

double difference_noise(const std::vector<double>& f, std::size_t begin, std::size_t end) {
  std::vector<double> diff;
  for (std::size_t j = begin + 1; j < end; ++j) diff.push_back(f[j] - f[j - 1]);
  if (diff.empty()) return 0.0;
  const double m = median(diff);
  for (double& v : diff) v = std::abs(v - m);
  return kMadToSd * median(diff) / std::sqrt(2.0);
}

Contact find_contact(const std::vector<double>& d, const std::vector<double>& f, std::size_t n, double window,
                     const ContactOptions& o) {
  Contact c;
  if (o.rule == ContactRule::off || n < o.min_baseline + kOnsetRun) return c;  // too short to hold air readings
  const double peak = *std::max_element(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n));
  const double rise = peak - f.front();
  if (never_rises(d, f, n, o.threshold)) {
    baseline_of(f, n, peak, c);  // never leaves the noise: refused by the caller
    c.onset = n;
    c.found = true;
    return c;
  }
  std::size_t m = 0;
  while (m < n && f[m] - f.front() < kBaselineFraction * rise) ++m;
  if (m < o.min_baseline) return c;  // starts at contact: the file's zero
  baseline_of(f, m, peak, c);
  c.onset = onset_of(f, n, c, o.threshold);
  if (c.onset >= o.min_baseline && c.onset < n) {  // again from the readings before the onset
    baseline_of(f, c.onset, peak, c);
    c.onset = onset_of(f, n, c, o.threshold);
  }
  // The leading readings were no baseline (the rise is too weak for the noise
  // they suggest, or begins among them): the file starts at contact.
  if (c.onset < o.min_baseline || c.onset >= n) return Contact{};
  c.found = true;
  // Readings the loading line says were already in contact are no baseline:
  // with fewer than min_baseline readings before it, the file starts at contact.
  const double at = toe_intercept(d, f, n, window, c);
  const double last_air = d[std::min(o.min_baseline, c.onset) - 1];
  if (std::isfinite(at) && at < last_air) return Contact{};
  c.displacement = d[c.onset - 1];
  if (o.rule == ContactRule::toe) {
    c.toe_flag = !(at <= d[c.onset]);  // a line that does not rise, or meets zero after the onset
    if (!c.toe_flag) c.displacement = at;
  }
  if (!contact_is_evidenced(d, f, n, window, c)) return Contact{};
  return c;
}

Break find_break(const std::vector<double>& d, const std::vector<double>& f, std::size_t n, double window,
                 const Contact& c) {
  Break b;
  const double noise = c.found ? c.noise : difference_noise(f, 0, n);
  double top = -1e300;
  for (std::size_t j = c.onset; j < n && d[j] - c.displacement <= window * (1.0 + 1e-9); ++j) {
    const double fj = f[j] - c.tare;
    if (fj > top) {
      top = fj;
      continue;
    }
    if (top > 0 && fj < 0.9 * top && top - fj > 10.0 * noise) {
      b.found = true;
      b.last = j - 1;
      b.displacement = d[j - 1] - c.displacement;
      b.force = f[j - 1] - c.tare;
      b.after = fj;
      return b;
    }
  }
  return b;
}

}  // namespace swelldem::fit
