// dem/bodies.hpp — the bodies of a DEM scene: particles, the fixed walls and the top plate.
//
// The bodies are spheres for mass (rho 4/3 pi r³), inertia (2/5 m r²) and contacts. In the 2D layer
// (the default) centres move in the (x, y) plane and spin about z only; in the 3D cell they move in
// (x, y, z) and spin about any axis. y is vertical in both (gravity, the floor, the plate), so every
// measure of height is the same code in both. Particles are a structure of arrays (the force loop's
// cache: one array per quantity, index i is one sphere); the arrays of the third dimension (z, vz,
// fz, omega_x, omega_y, torque_x, torque_y) are empty in 2D, so the 2D layer carries nothing of 3D.
// The walls of the 2D layer are the planes x = 0, x = width and y = 0, each present or not; the 3D
// cell has the floor y = 0 and a vertical cylinder of diameter `width` whose axis is the line
// x = z = width/2 in place of the side walls. The plate is a rigid horizontal face above the
// packing that moves vertically under a prescribed load. Walls, cylinder and plate are rigid, do
// not rotate and share one stiffness; a contact treats them as a body j of radius and mass
// infinite (R* = r_i, m* = m_i: the cylinder's curvature is left out of R*, see docs/model.md).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace swelldem::dem {

// Structure of arrays: index i is one sphere.
struct Particles {
  int dimension = 2;               // 2: the (x, y) layer; 3: the cell (the arrays of z are filled)
  std::vector<double> x, y;        // m, centre
  std::vector<double> vx, vy;      // m/s
  std::vector<double> omega;       // rad/s, spin about z
  std::vector<double> fx, fy;      // N, contact force of the last evaluation (no gravity, no damping)
  std::vector<double> torque;      // N m, about z
  std::vector<double> z, vz, fz;   // 3D only: m, m/s, N
  std::vector<double> omega_x, omega_y, torque_x, torque_y;  // 3D only: rad/s and N m about x and y
  std::vector<double> r;           // m, current radius
  std::vector<double> m, inv_m;    // kg, 1/kg
  std::vector<double> inv_I;       // 1/(kg m²); 0 locks the rotation
  std::vector<double> k;           // current particle stiffness (N/m² Hertz, N/m linear)

  std::size_t size() const { return x.size(); }
  // Appends a sphere at rest with mass rho 4/3 pi r³ and inertia 2/5 m r².
  void add(double x, double y, double r, double rho, double k);
  // The same in 3D (the first sphere added decides the dimension; the two are not mixed).
  void add(double x, double y, double z, double r, double rho, double k);
  // The arrays that hold a value per particle in this dimension (for size checks and resets).
  std::vector<const std::vector<double>*> arrays() const;
  std::vector<std::vector<double>*> arrays();
};

// Index of the first particle with a non-finite position or velocity, or -1.
long first_non_finite(const Particles& p);
// The fastest particle (for messages); -1 when there is none.
long fastest_particle(const Particles& p);

struct Walls {
  bool left = false, right = false, bottom = false;  // x = 0, x = width, y = 0
  double width = 0.0;                                // m (3D: the cylinder's diameter)
  double k = 0.0;                                    // wall stiffness (same unit as the particles' k)
  bool cylinder = false;  // 3D: the vertical cylinder of diameter width, axis x = z = width/2 (no left/right)
};

// The cell as a writer of snapshots (VTK) draws it: the dimension, the side walls or the cylinder,
// the floor and the plate, in m.
struct CellGeometry {
  int dimension = 2;
  double width = 0.0;                 // 2D: distance between the side walls; 3D: cylinder diameter
  double axis_x = 0.0, axis_z = 0.0;  // 3D: the cylinder's axis (vertical line); 2D: 0
  bool floor = false;                 // the plane y = 0
  bool plate = false;                 // the plate is on
  double plate_y = 0.0;               // m, the plate's lower face
};


struct Plate {
  bool active = false;
  double y = 0.0;       // m, height of the plate's lower face
  double v = 0.0;       // m/s, vertical velocity
  double mass = 0.0;    // kg
  double load = 0.0;    // N, downward force applied to the plate
  double contact_force = 0.0;  // N, upward force of the particles (last evaluation)
};
CellGeometry cell_geometry(int dimension, const Walls& walls, const Plate& plate);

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
