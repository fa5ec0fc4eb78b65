#include "swelldem/dem/resources.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "swelldem/dem/drivers.hpp"
#include "swelldem/error.hpp"

namespace swelldem::dem {
namespace {

// Bytes per particle: the engine's Particles (15 doubles, up to twice that while growing by
// push_back), its half-kick predictor, positions at the last build and wall histories (9 doubles),
// its cell list (about 10 int32), the growth hook's x = 0 values (5 doubles) and the packing's two
// stored states, deposited and loaded (2 x 19 doubles: the state and the wall histories).
constexpr double kParticleBytes = 2 * 15 * 8 + 9 * 8 + 10 * 4 + 5 * 8 + 2 * 19 * 8;
// Bytes per neighbour pair: indices (2 int32), tangential history (1 double), the force loop's
// scratch (5 doubles), the rebuild's new lists (2 int32 + 1 double) and the history in the
// packing's two stored states (2 x (2 int32 + 1 double)).
constexpr double kPairBytes = 2 * 4 + 8 + 5 * 8 + 2 * 4 + 8 + 2 * (2 * 4 + 8);
// The same in the 3D cell: Particles 24 doubles (z, vz, fz and the spin and torque about x and
// y added), the predictor, build positions and four walls' 3-vector histories (18 doubles), the
// packing's two states (2 x 28 doubles); a pair's history is a 3-vector and pass 1 writes 9
// doubles per pair (force, two torques).
constexpr double kParticleBytes3 = 2 * 24 * 8 + 18 * 8 + 10 * 4 + 5 * 8 + 2 * 28 * 8;
constexpr double kPairBytes3 = 2 * 4 + 3 * 8 + 9 * 8 + 2 * 4 + 3 * 8 + 2 * (2 * 4 + 3 * 8);
// Bytes per recorded curve point: the point (9 doubles) and its CSV line (9 numbers of ~24 characters).
constexpr double kCurvePointBytes = 9 * 8 + 9 * 24;
// Bytes per particle in one VTK snapshot's text (about 12 numbers of ~17 characters in 2D, 18 in
// 3D: z and the vectors' third components), string growth included.
constexpr double kVtkBytesPerParticle = 2 * 12 * 17;
constexpr double kVtkBytesPerParticle3 = 2 * 18 * 17;
constexpr double kDensestPacking = 0.9069;   // hexagonal packing of equal disks
constexpr double kDensestPacking3 = 0.7405;  // close packing of equal spheres

std::string bytes(double b) {
  if (b >= 1024.0 * 1024 * 1024) return fmt::format("{:.3g} GiB", b / (1024.0 * 1024 * 1024));
  if (b >= 1024.0 * 1024) return fmt::format("{:.3g} MiB", b / (1024.0 * 1024));
  return fmt::format("{:.3g} KiB", b / 1024.0);
}

}  // namespace

MemoryEstimate estimate_memory(const Scene& s) {
  MemoryEstimate e;
  const double n = std::max(0, s.n_particles);
  // Neighbours of a sphere: centres closer than d_max + skin; spheres of radius >= d_min/2 packed
  // at most hexagonally in the disk (2D layer) or closely in the ball (3D cell) of radius
  // d_max + skin + d_min/2 around it.
  const bool cell = s.dimension == 3;
  const double r_min = 0.5 * s.d_min, reach = s.d_max * (1.0 + s.skin) + r_min;
  const double ratio = r_min > 0 ? reach / r_min : 0.0;
  const double neighbours = r_min <= 0 ? n : cell ? kDensestPacking3 * ratio * ratio * ratio : kDensestPacking * ratio * ratio;
  e.pairs_per_particle = std::min(0.5 * neighbours, 0.5 * std::max(0.0, n - 1));
  e.particles = n * (cell ? kParticleBytes3 : kParticleBytes);
  e.neighbours = n * e.pairs_per_particle * (cell ? kPairBytes3 : kPairBytes);
  const bool adaptive = s.driver == Driver::quasi_static && s.qs_curve_tolerance > 0;
  e.curve = (static_cast<double>(std::max(0, s.curve_points)) * (adaptive ? 16.0 : 1.0) + 2.0) * kCurvePointBytes;
  e.vtk_snapshot = n * (cell ? kVtkBytesPerParticle3 : kVtkBytesPerParticle);
  return e;
}

void check_memory(const Scene& s) {
  const MemoryEstimate e = estimate_memory(s);
  if (e.total() <= kMemoryBound) return;
  const char* key = e.curve > e.total() / 2 ? "curve_points" : "n_particles";
  throw InputError(fmt::format(
      "invalid scene: {} = {}: the run would need about {} of memory (particles {}, neighbour list {} at {:.3g} "
      "pairs per particle, curve {}, one VTK snapshot {}), more than the {} a run may use; use fewer {}",
      key, key == std::string("curve_points") ? s.curve_points : s.n_particles, bytes(e.total()), bytes(e.particles),
      bytes(e.neighbours), e.pairs_per_particle, bytes(e.curve), bytes(e.vtk_snapshot), bytes(kMemoryBound),
      key == std::string("curve_points") ? "curve points" : "particles"));
}

}  // namespace swelldem::dem
