// The measures of a DEM state (see measures.hpp).
#include "swelldem/dem/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swelldem::dem {

void add_block(ContactStats& total, const ContactStats& b) {
  if (b.max_overlap_ratio > total.max_overlap_ratio) {
    total.max_overlap_ratio = b.max_overlap_ratio;
    total.max_overlap_particle = b.max_overlap_particle;
  }
  total.kn_max = std::max(total.kn_max, b.kn_max);
  total.sum_normal_force += b.sum_normal_force;
  total.sum_overlap += b.sum_overlap;
  total.sum_radius += b.sum_radius;
  total.pair_contacts += b.pair_contacts;
  total.wall_contacts += b.wall_contacts;
}

namespace {
// Kinetic energy, the sum of |net force| and the highest particle top, in 3D.
void particle_sums_3d(const Particles& p, double gx, double gy, double gz, double& ke, double& net, double& top) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    ke += 0.5 * p.m[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    const double w2 = p.omega_x[i] * p.omega_x[i] + p.omega_y[i] * p.omega_y[i] + p.omega[i] * p.omega[i];
    if (p.inv_I[i] > 0) ke += 0.5 * w2 / p.inv_I[i];
    const double Fx = p.fx[i] + p.m[i] * gx, Fy = p.fy[i] + p.m[i] * gy, Fz = p.fz[i] + p.m[i] * gz;
    net += std::sqrt(Fx * Fx + Fy * Fy + Fz * Fz);
    top = std::max(top, p.y[i] + p.r[i]);
  }
}
}  // namespace

Measures measure(const Particles& p, const Plate& plate, const ContactStats& s, double gx, double gy, double gz) {
  const std::size_t n = p.size();
  double ke = 0.0, net = 0.0, top = -std::numeric_limits<double>::infinity();
  if (p.dimension == 3) particle_sums_3d(p, gx, gy, gz, ke, net, top);
  else
    for (std::size_t i = 0; i < n; ++i) {
      ke += 0.5 * p.m[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
      if (p.inv_I[i] > 0) ke += 0.5 * p.omega[i] * p.omega[i] / p.inv_I[i];
      const double Fx = p.fx[i] + p.m[i] * gx, Fy = p.fy[i] + p.m[i] * gy;
      net += std::sqrt(Fx * Fx + Fy * Fy);
      top = std::max(top, p.y[i] + p.r[i]);
    }
  Measures out{};
  const long contacts = s.pair_contacts + s.wall_contacts;
  double ub = contacts > 0 && s.sum_normal_force > 0
                  ? (net / static_cast<double>(n)) / (s.sum_normal_force / static_cast<double>(contacts))
                  : std::numeric_limits<double>::infinity();
  if (plate.active) {
    ke += 0.5 * plate.mass * plate.v * plate.v;
    if (plate.load > 0) ub = std::max(ub, std::abs(plate.contact_force - plate.load) / plate.load);
  }
  out.kinetic_energy = ke;
  out.unbalanced_force = ub;
  out.max_overlap_ratio = s.max_overlap_ratio;
  out.coordination = 2.0 * static_cast<double>(s.pair_contacts) / static_cast<double>(n);
  out.plate_gap = plate.active ? plate.y - top : 0.0;
  return out;
}

double normal_elastic_energy(ContactLaw law, const Particles& p, const NeighbourList& list, const Walls& W,
                             const Plate& plate) {
  auto energy = [&](double kc, double rstar, double delta) {
    return with_contact_law(law, [&](auto l) { return l.energy(kc, rstar, delta); });
  };
  double e = 0.0;
  const bool three = p.dimension == 3;
  for (std::size_t c = 0; c < list.size(); ++c) {
    const auto i = static_cast<std::size_t>(list.pi[c]), j = static_cast<std::size_t>(list.pj[c]);
    const double d = three ? std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i])
                           : std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    const double rs = p.r[i] + p.r[j];
    if (d < rs) e += energy(contact_stiffness(p.k[i], p.k[j]), p.r[i] * p.r[j] / rs, rs - d);
  }
  const std::array<Plane, 4> bodies = planes(W, plate);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double kc = W.k > 0 ? contact_stiffness(p.k[i], W.k) : p.k[i];
    if (W.cylinder) {  // overlap r - (R - rho)
      const double R = 0.5 * W.width, delta = p.r[i] - (R - std::hypot(p.x[i] - R, p.z[i] - R));
      if (delta > 0) e += energy(kc, p.r[i], delta);
    }
    for (const Plane& pl : bodies) {
      const double delta = pl.present ? p.r[i] - (pl.offset - pl.sign * (pl.axis == 0 ? p.x[i] : p.y[i])) : 0.0;
      if (delta > 0) e += energy(kc, p.r[i], delta);
    }
  }
  return e;
}

}  // namespace swelldem::dem
