// fit/synthetic.hpp — synthetic single-particle compression tests with known truth.
//
// The fitter is verified and benchmarked against data whose parameters are
// known, shaped like the paper's appendix: a few water contents, ≥ 9 tests
// each, diameters uniform in [625, 800] µm, displacements 0..30 µm. Each test
// follows F = k(x)·2r·δ·m_i + e, with k(x) from eq. 2, a per-test lognormal
// factor m_i of mean 1 (coefficient of variation falling linearly from the
// driest to the wettest group: dry grains scatter more), additive measurement
// noise e ~ N(0, σ²), and optional brittle breaks: at a displacement inside
// the window the force drops to a fraction of its value and the slope after
// the break is reduced by the same fraction. Another law k(x) can stand in for
// eq. 2 (SyntheticOptions::stiffness). Optionally the record is shaped as a
// machine writes it (travel in air before contact, a tare, negative noise)
// and the test is cyclic (loading, hold with relaxation, unloading).
//
// Reproducible everywhere: the only random source is swelldem::Rng
// (random.hpp: std::mt19937_64 with 53-bit uniforms and Box–Muller normals,
// not the std distributions, whose algorithms differ between libraries).
//
// Usage:
//   swelldem::fit::SyntheticOptions o;             // the shipped data set's defaults
//   auto tests = swelldem::fit::synthesize_compression(o);
//   std::string csv = swelldem::fit::compression_csv(tests, swelldem::fit::CsvUnits::um_N_percent);
//   auto data = swelldem::fit::make_compression_data(tests, {});
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "swelldem/fit/compression.hpp"

namespace swelldem::fit {

struct SyntheticOptions {
  double k0 = 4.29e8;     // N/m², eq. 2
  double beta_k = 0.01;
  double gamma_k = 12.0;
  // k(x) in N/m² used instead of eq. 2 when set: data from another law, to
  // check that the fitter says when eq. 2 does not describe them.
  std::function<double(double)> stiffness;
  std::vector<double> x = {0.0405, 0.0789, 0.0980, 0.1155, 0.181};  // water contents (fraction)
  int tests_per_group = 10;
  double diameter_min = 625e-6;   // m
  double diameter_max = 800e-6;   // m
  double displacement_max = 30e-6;   // m
  double displacement_step = 1e-6;   // m (sampled from 0)
  double cv_dry = 0.25;    // per-test scatter (coefficient of variation) at the driest group
  double cv_wet = 0.08;    // ... at the wettest group, linear in x between
  double noise = 0.01;     // N, standard deviation of the additive force noise
  int breaks = 3;          // number of brittle tests, chosen among the two driest groups
  double break_min = 10e-6, break_max = 22e-6;  // m, where a brittle test breaks
  double break_drop_min = 0.35, break_drop_max = 0.6;  // force after the break / before
  bool quantize = true;    // round diameters to 0.01 µm and forces to 0.01 mN, as a file holds them
  std::uint64_t seed = 20240611;
  // A record as a testing machine writes it (all 0: a file cleaned by hand,
  // starting at contact, forces clipped at 0): the piston travels in air for a
  // seating distance uniform in [seating_min, seating_max] before it touches
  // the particle, and the load cell reads a tare uniform in ±tare_max plus the
  // noise throughout, negative readings included.
  double seating_min = 0.0, seating_max = 0.0;  // m
  double tare_max = 0.0;                         // N
  // Cyclic tests (0: load once): from contact, cycle n loads to n · cycle_step,
  // holds for hold_points readings while the force relaxes by `relaxation`
  // (fraction of the force at the hold's start, exponential in the readings),
  // and unloads to the contact position with the unloading stiffness
  // unloading_ratio · the loading one (the force stays at 0 once it gets
  // there; the next loading starts where it reached 0).
  int cycles = 0;
  double cycle_step = 10e-6;  // m
  int hold_points = 30;
  double relaxation = 0.05;
  double unloading_ratio = 1.0;
};

// One synthetic test before analysis (SI units, the fields that a file holds).
// Test ids are "w<percent>_<n>", e.g. "w4.05_03".
std::vector<CompressionTest> synthesize_compression(const SyntheticOptions& options);

// Ids of the tests synthesize_compression() made brittle (for tests and the README).
std::vector<std::string> synthetic_broken_ids(const SyntheticOptions& options);

enum class CsvUnits { um_N_percent, mm_mN_fraction };

// Long-format CSV (header + one row per point): test_id, w_percent|x,
// diameter_um|diameter_mm, displacement_um|displacement_mm, force_N|force_mN.
std::string compression_csv(const std::vector<CompressionTest>& tests, CsvUnits units);

}  // namespace swelldem::fit
