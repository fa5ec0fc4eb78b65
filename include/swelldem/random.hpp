// random.hpp — the one portable random source of swelldem.
//
// Shipped synthetic data and seeded ensembles must be the same on every
// machine and standard library. std::mt19937_64's output is fixed by the C++
// standard, but std::uniform_real_distribution and std::normal_distribution
// are not; so variates are derived here: 53-bit uniforms and Box–Muller
// normals.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace swelldem {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1), from the top 53 bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal, Box–Muller (pairs; the second of a pair is kept).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double rad = std::sqrt(-2.0 * std::log(u1));
    spare_ = rad * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return rad * std::cos(2.0 * std::numbers::pi * u2);
  }
  std::uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace swelldem
