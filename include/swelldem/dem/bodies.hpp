// dem/bodies.hpp — the bodies of a DEM scene: particles, the fixed walls and the top plate.
//
// Centres move in the (x, y) plane, rotation about z only, but the bodies are 3D spheres for mass
// (rho 4/3 pi r³), inertia (2/5 m r²) and contacts. Particles are a structure of arrays (the force
// loop's cache: one array per quantity, index i is one sphere). The walls are the planes x = 0,
// x = width and y = 0, each present or not; the plate is a rigid horizontal face above the packing
// that moves vertically under a prescribed load. Walls and plate are rigid, do not rotate and
// share one stiffness; a contact treats them as a body j of radius and mass infinite (R* = r_i,
// m* = m_i).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace swelldem::dem {

// Structure of arrays: index i is one sphere.
struct Particles {
  std::vector<double> x, y;        // m, centre
  std::vector<double> vx, vy;      // m/s
  std::vector<double> omega;       // rad/s, spin about z
  std::vector<double> fx, fy;      // N, contact force of the last evaluation (no gravity, no damping)
  std::vector<double> torque;      // N m
  std::vector<double> r;           // m, current radius
  std::vector<double> m, inv_m;    // kg, 1/kg
  std::vector<double> inv_I;       // 1/(kg m²); 0 locks the rotation
  std::vector<double> k;           // current particle stiffness (N/m² Hertz, N/m linear)

  std::size_t size() const { return x.size(); }
  // Appends a sphere at rest with mass rho 4/3 pi r³ and inertia 2/5 m r².
  void add(double x, double y, double r, double rho, double k);
};

// Index of the first particle with a non-finite position or velocity, or -1.
long first_non_finite(const Particles& p);
// The fastest particle (for messages); -1 when there is none.
long fastest_particle(const Particles& p);

struct Walls {
  bool left = false, right = false, bottom = false;  // x = 0, x = width, y = 0
  double width = 0.0;                                // m
  double k = 0.0;                                    // wall stiffness (same unit as the particles' k)
};

struct Plate {
  bool active = false;
  double y = 0.0;       // m, height of the plate's lower face
  double v = 0.0;       // m/s, vertical velocity
  double mass = 0.0;    // kg
  double load = 0.0;    // N, downward force applied to the plate
  double contact_force = 0.0;  // N, upward force of the particles (last evaluation)
};

// A wall or the plate as the force loop sees it: an axis-aligned rigid plane that particles touch
// from one side. Particle i's overlap with it is r_i - (offset - sign c_i), c_i its centre's
// coordinate along the plane's axis (x or y); the normal from the particle to the plane is sign
// along that axis. Rigid and not rotating; it may move vertically (the plate).
struct Plane {
  bool present = false;
  int axis = 0;         // 0: x (a side wall), 1: y (the floor, the plate)
  double sign = 1.0;    // +1 or -1: the normal from the particle to the plane along the axis
  double offset = 0.0;  // m, sign times the plane's coordinate
  double vy = 0.0;      // m/s, vertical velocity
  double dvy = 0.0;     // m/s, its predicted change to the end of the step (the damping's predictor)
  double nx() const { return axis == 0 ? sign : 0.0; }
  double ny() const { return axis == 1 ? sign : 0.0; }
};
// The bodies a particle can touch besides particles, in the order of their tangential histories
// (EngineState::wall_ft) and of the forces on a particle: left wall, right wall, floor, plate.
std::array<Plane, 4> planes(const Walls& walls, const Plate& plate);

}  // namespace swelldem::dem
