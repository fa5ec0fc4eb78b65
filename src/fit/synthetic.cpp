#include "swelldem/fit/synthetic.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/material.hpp"
#include "swelldem/random.hpp"

namespace swelldem::fit {

namespace {

void check(const SyntheticOptions& o) {
  const SofteningLaw law(o.k0, o.beta_k, o.gamma_k);  // validates the eq. 2 parameters
  (void)law;
  if (o.x.empty()) throw InputError("synthetic data: give at least one water content");
  for (double x : o.x) check_x(x);
  if (o.tests_per_group < 1) throw InputError("synthetic data: tests per group must be >= 1");
  if (!(o.diameter_min > 0.0) || o.diameter_max < o.diameter_min)
    throw InputError("synthetic data: need 0 < diameter_min <= diameter_max");
  if (!(o.displacement_step > 0.0) || o.displacement_max < o.displacement_step)
    throw InputError("synthetic data: need 0 < displacement step <= displacement max");
  if (o.cv_dry < 0.0 || o.cv_wet < 0.0 || o.noise < 0.0)
    throw InputError("synthetic data: scatter and noise must be >= 0");
  if (o.breaks < 0) throw InputError("synthetic data: the number of brittle tests must be >= 0");
  if (o.seating_min < 0.0 || o.seating_max < o.seating_min || o.tare_max < 0.0)
    throw InputError("synthetic data: need 0 <= seating min <= seating max and tare >= 0");
  if (o.cycles < 0 || (o.cycles > 0 && (!(o.cycle_step > 0.0) || o.hold_points < 1 || !(o.unloading_ratio > 0.0))))
    throw InputError("synthetic data: cycles need a positive cycle step, hold points and unloading ratio");
  if (o.break_drop_min <= 0.0 || o.break_drop_max > 1.0 || o.break_drop_max < o.break_drop_min)
    throw InputError("synthetic data: need 0 < break drop min <= break drop max <= 1");
}

std::string test_id(double x, int n) { return fmt::format("w{:g}_{:02d}", std::round(x * 1e4) / 100.0, n); }

// Indices (group-major) of the brittle tests: drawn without replacement among
// the tests of the two driest groups, the first draws of the stream.
std::vector<int> broken_indices(const SyntheticOptions& o, Rng& rng) {
  const int pool = o.tests_per_group * std::min<int>(2, static_cast<int>(o.x.size()));
  std::vector<int> sorted_groups(o.x.size());
  for (std::size_t g = 0; g < o.x.size(); ++g) sorted_groups[g] = static_cast<int>(g);
  std::stable_sort(sorted_groups.begin(), sorted_groups.end(), [&](int a, int b) { return o.x[a] < o.x[b]; });
  std::vector<int> candidates;
  for (int i = 0; i < pool; ++i)
    candidates.push_back(sorted_groups[static_cast<std::size_t>(i / o.tests_per_group)] * o.tests_per_group +
                         i % o.tests_per_group);
  std::vector<int> chosen;
  for (int b = 0; b < o.breaks && !candidates.empty(); ++b) {
    const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(candidates.size()));
    chosen.push_back(candidates[j]);
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(j));
  }
  return chosen;
}

bool machine_record(const SyntheticOptions& o) { return o.seating_max > 0.0 || o.tare_max > 0.0 || o.cycles > 0; }

// The true net force along a cyclic (or single) loading path, as readings.
struct Path {
  std::vector<double> delta, force;  // m from contact, N
};

void add_reading(Path& p, double delta, double force) {
  p.delta.push_back(delta);
  p.force.push_back(force);
}

// From contact: one loading to displacement_max, or `cycles` cycles of
// loading (slope k̃ from where the force last reached 0), hold with
// relaxation, and unloading (slope unloading_ratio · k̃) to the contact.
Path loading_path(const SyntheticOptions& o, double slope) {
  Path p;
  const double step = o.displacement_step;
  if (o.cycles == 0) {
    for (double d = 0.0; d <= o.displacement_max + 1e-12; d += step) add_reading(p, d, slope * d);
    return p;
  }
  double zero_at = 0.0;  // where the force reached 0 on the last unloading
  for (int n = 1; n <= o.cycles; ++n) {
    const double top = n * o.cycle_step;
    const auto up = static_cast<int>(std::round(top / step));
    for (int j = 0; j <= up; ++j) add_reading(p, j * step, std::max(0.0, slope * (j * step - zero_at)));
    const double f_top = p.force.back();
    for (int h = 1; h <= o.hold_points; ++h)
      add_reading(p, top, f_top * (1.0 - o.relaxation * (1.0 - std::exp(-3.0 * h / o.hold_points)) /
                                           (1.0 - std::exp(-3.0))));
    const double f_hold = p.force.back(), slope_u = o.unloading_ratio * slope;
    zero_at = top - f_hold / slope_u;
    for (int j = up - 1; j >= 0; --j) add_reading(p, j * step, std::max(0.0, f_hold - slope_u * (top - j * step)));
  }
  return p;
}

// A record as a machine writes it: readings in air over the seating travel,
// then the path, every reading plus the tare and noise (not clipped).
void machine_readings(const SyntheticOptions& o, double slope, Rng& rng, CompressionTest& t) {
  const double seating = o.seating_min + (o.seating_max - o.seating_min) * rng.uniform();
  const double tare = o.tare_max * (2.0 * rng.uniform() - 1.0);
  const Path p = loading_path(o, slope);
  auto reading = [&](double d, double f_true) {
    const double f = f_true + tare + (o.noise > 0.0 ? o.noise * rng.normal() : 0.0);
    t.displacement.push_back(d);
    t.force.push_back(o.quantize ? std::round(f * 1e5) / 1e5 : f);
    t.line.push_back(0);
  };
  for (double d = 0.0; d < seating; d += o.displacement_step) reading(d, 0.0);
  for (std::size_t j = 0; j < p.delta.size(); ++j) reading(seating + p.delta[j], p.force[j]);
}

}  // namespace

std::vector<CompressionTest> synthesize_compression(const SyntheticOptions& o) {
  check(o);
  Rng rng(o.seed);
  const std::vector<int> broken = broken_indices(o, rng);
  const SofteningLaw law(o.k0, o.beta_k, o.gamma_k);
  const double x_lo = *std::min_element(o.x.begin(), o.x.end());
  const double x_hi = *std::max_element(o.x.begin(), o.x.end());
  const auto n_steps = static_cast<int>(std::floor(o.displacement_max / o.displacement_step + 1e-9));

  std::vector<CompressionTest> tests;
  for (std::size_t g = 0; g < o.x.size(); ++g) {
    const double x = o.x[g];
    const double k = o.stiffness ? o.stiffness(x) : law.stiffness(x);  // eq. 2 unless another law is given
    if (!(k > 0.0) || !std::isfinite(k))
      throw InputError(fmt::format("synthetic data: the stiffness law gives k = {} at x = {}", k, x));
    const double s = x_hi > x_lo ? (x - x_lo) / (x_hi - x_lo) : 0.0;
    const double cv = o.cv_dry + (o.cv_wet - o.cv_dry) * s;
    // lognormal factor of mean 1 and coefficient of variation cv
    const double sigma_ln = std::sqrt(std::log1p(cv * cv));
    for (int n = 0; n < o.tests_per_group; ++n) {
      const int index = static_cast<int>(g) * o.tests_per_group + n;
      CompressionTest t;
      t.id = test_id(x, n + 1);
      t.x = x;
      // diameter rounded to 0.01 µm, as a file would hold it
      const double dia = o.diameter_min + (o.diameter_max - o.diameter_min) * rng.uniform();
      t.diameter = o.quantize ? std::round(dia * 1e8) / 1e8 : dia;
      t.diameter_given = true;
      const double factor = std::exp(sigma_ln * rng.normal() - 0.5 * sigma_ln * sigma_ln);
      const double slope = k * t.diameter * factor;  // N/m: F = k(x)·2r·δ·m_i
      const bool is_broken = std::find(broken.begin(), broken.end(), index) != broken.end();
      double at = 2.0 * o.displacement_max, drop = 1.0;
      if (is_broken) {
        at = o.break_min + (o.break_max - o.break_min) * rng.uniform();
        drop = o.break_drop_min + (o.break_drop_max - o.break_drop_min) * rng.uniform();
      }
      if (machine_record(o)) {
        machine_readings(o, slope, rng, t);
        tests.push_back(std::move(t));
        continue;
      }
      for (int j = 0; j <= n_steps; ++j) {
        const double d = j * o.displacement_step;
        const double f_true = slope * d * (d >= at ? drop : 1.0);
        const double e = o.noise > 0.0 ? o.noise * rng.normal() : 0.0;
        // a load cell zeroed at contact reads no negative force; 0.01 mN resolution
        const double f = std::max(0.0, o.quantize ? std::round((f_true + e) * 1e5) / 1e5 : f_true + e);
        t.displacement.push_back(d);
        t.force.push_back(f);
        t.line.push_back(0);
      }
      tests.push_back(std::move(t));
    }
  }
  return tests;
}

std::vector<std::string> synthetic_broken_ids(const SyntheticOptions& o) {
  check(o);
  Rng rng(o.seed);
  std::vector<int> broken = broken_indices(o, rng);
  std::sort(broken.begin(), broken.end());
  std::vector<std::string> ids;
  for (int b : broken)
    ids.push_back(test_id(o.x[static_cast<std::size_t>(b / o.tests_per_group)], b % o.tests_per_group + 1));
  return ids;
}

std::string compression_csv(const std::vector<CompressionTest>& tests, CsvUnits units) {
  const bool um = units == CsvUnits::um_N_percent;
  std::string s = um ? "test_id,w_percent,diameter_um,displacement_um,force_N\n"
                     : "test_id,x,diameter_mm,displacement_mm,force_mN\n";
  for (const auto& t : tests) {
    const double w = um ? t.x * 100.0 : t.x;
    const double dia = um ? t.diameter * 1e6 : t.diameter * 1e3;
    for (std::size_t j = 0; j < t.displacement.size(); ++j) {
      const double d = um ? t.displacement[j] * 1e6 : t.displacement[j] * 1e3;
      const double f = um ? t.force[j] : t.force[j] * 1e3;
      s += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g}\n", t.id, w, dia, d, f);
    }
  }
  return s;
}

}  // namespace swelldem::fit
