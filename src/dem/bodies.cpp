// The bodies of a DEM scene (see bodies.hpp).
#include "swelldem/dem/bodies.hpp"

#include <cmath>

#include "swelldem/material.hpp"

namespace swelldem::dem {

void Particles::add(double x_, double y_, double r_, double rho, double k_) {
  const double mass = sphere_mass(rho, r_);
  x.push_back(x_);
  y.push_back(y_);
  vx.push_back(0.0);
  vy.push_back(0.0);
  omega.push_back(0.0);
  fx.push_back(0.0);
  fy.push_back(0.0);
  torque.push_back(0.0);
  r.push_back(r_);
  m.push_back(mass);
  inv_m.push_back(1.0 / mass);
  inv_I.push_back(1.0 / sphere_inertia(mass, r_));
  k.push_back(k_);
}

void Particles::add(double x_, double y_, double z_, double r_, double rho, double k_) {
  dimension = 3;
  add(x_, y_, r_, rho, k_);
  z.push_back(z_);
  for (auto* v : {&vz, &fz, &omega_x, &omega_y, &torque_x, &torque_y}) v->push_back(0.0);
}

std::vector<std::vector<double>*> Particles::arrays() {
  std::vector<std::vector<double>*> a = {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &r, &m, &inv_m, &inv_I, &k};
  if (dimension == 3) a.insert(a.end(), {&z, &vz, &fz, &omega_x, &omega_y, &torque_x, &torque_y});
  return a;
}

std::vector<const std::vector<double>*> Particles::arrays() const {
  const std::vector<std::vector<double>*> a = const_cast<Particles*>(this)->arrays();  // the one list, read only
  return {a.begin(), a.end()};
}

CellGeometry cell_geometry(int dimension, const Walls& W, const Plate& plate) {
  const double axis = dimension == 3 ? 0.5 * W.width : 0.0;
  return {dimension, W.width, axis, axis, W.bottom, plate.active, plate.y};
}

std::array<Plane, 4> planes(const Walls& W, const Plate& plate) {
  return {Plane{W.left, 0, -1.0, 0.0, 0.0, 0.0}, Plane{W.right, 0, 1.0, W.width, 0.0, 0.0},
          Plane{W.bottom, 1, -1.0, 0.0, 0.0, 0.0}, Plane{plate.active, 1, 1.0, plate.y, plate.v, 0.0}};
}

long first_non_finite(const Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.vx[i]) || !std::isfinite(p.vy[i]) ||
        !std::isfinite(p.omega[i]))
      return static_cast<long>(i);
  if (p.dimension == 3)
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!std::isfinite(p.z[i]) || !std::isfinite(p.vz[i]) || !std::isfinite(p.omega_x[i]) || !std::isfinite(p.omega_y[i]))
        return static_cast<long>(i);
  return -1;
}

long fastest_particle(const Particles& p) {
  long best = -1;
  double v2 = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double s = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + (p.dimension == 3 ? p.vz[i] * p.vz[i] : 0.0);
    if (s > v2) {
      v2 = s;
      best = static_cast<long>(i);
    }
  }
  return best;
}

}  // namespace swelldem::dem
