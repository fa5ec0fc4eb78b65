// workflow/synthetic_oedometer.hpp — an example "measured" oedometer curve with known truth.
//
// swelldem ships no lab oedometer data, so the example measured curve is made
// from a DEM prediction (another packing seed than the default scene), put on
// a time axis with eq. 3 (x = x_max (1 − e^(−t/τ))) and given Gaussian noise:
// a curve that looks like a lab file (time in hours, Δh/h0 in percent) and for
// which calibrate must find τ back. The recipe is written into the file's
// companion README (data/README.md) by whoever regenerates it.
#pragma once

#include <cstdint>
#include <string>

#include "swelldem/dem/simulation.hpp"

namespace swelldem {

struct SyntheticOedometerOptions {
  double tau_h = 6.0;        // h, τ of eq. 3 for the time axis
  double t_end_h = 27.0;     // h, last sample (4.5 τ: x ≈ 0.989 x_max)
  double dt_h = 0.5;         // h, sampling interval (first sample at dt_h)
  double noise = 1.0e-3;     // standard deviation of the added noise on Δh/h0 (fraction)
  std::uint64_t noise_seed = 4242;
};

// Refuses, before the DEM runs, options that could not make a curve from a
// run of `scene`: τ, the sampling interval and the last time must be finite
// and > 0 (noise >= 0), and the last sample time must map by eq. 3 inside the
// run's x range [0, x_end_fraction x_max]. The message names the option.
void check_synthetic_oedometer(const dem::Scene& scene, const SyntheticOedometerOptions& options);

// CSV with columns time_h, dh_h0_percent. Throws InputError when a sample
// time maps beyond the run's x range (shorten t_end_h or lengthen the run).
std::string synthetic_oedometer_csv(const dem::RunResult& run, double x_max, const SyntheticOedometerOptions& options);

}  // namespace swelldem
