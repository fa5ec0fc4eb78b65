// dem/measures.hpp — what a DEM state is measured by: contact statistics, energies, balance, gaps.
//
// The force loop gathers ContactStats as it goes (no extra pass over the contacts); measure() turns
// them and one pass over the particles into the quantities the drivers, the recorder and the
// guards read: kinetic energy, the unbalanced-force ratio (the quasi-static driver's relaxation
// criterion), the largest overlap, the coordination number and the plate's gap to the packing.
// normal_elastic_energy() is the elastic energy of the normal springs, for the verification of
// energy conservation (a pass over the pairs, not used in a run).
#pragma once

#include "swelldem/dem/bodies.hpp"
#include "swelldem/dem/contact_laws.hpp"
#include "swelldem/dem/neighbour_list.hpp"

namespace swelldem::dem {

// What the force loop measures as it goes (no extra pass).
struct ContactStats {
  double max_overlap_ratio = 0.0;  // max over contacts of delta / smaller radius
  long max_overlap_particle = -1;  // a particle of that contact
  double kn_max = 0.0;             // N/m, stiffest contact
  double sum_normal_force = 0.0;   // N, over all contacts (walls and plate included)
  double sum_overlap = 0.0, sum_radius = 0.0;  // m, sums of delta and of the mean radius of each contact (wall: r_i)
  long pair_contacts = 0, wall_contacts = 0;
};

// Adds the statistics b of a block of contacts to the total of the blocks before it (the first
// block with the largest overlap names its particle).
void add_block(ContactStats& total, const ContactStats& b);

struct Measures {
  double kinetic_energy;     // J, translation + rotation of the particles + plate
  double unbalanced_force;   // max(mean |net force on a particle| / mean |contact normal force|, |plate net|/load)
  double max_overlap_ratio;  // delta / smaller radius
  double coordination;       // 2 * particle-particle contacts / particles
  double plate_gap;          // m, plate face minus highest particle top (> 0: plate not touching)
};

// The measures of particles p (contact forces of the last evaluation, gravity (gx, gy, gz) in m/s²;
// gz in 3D only) and the plate, with the statistics s of that evaluation.
Measures measure(const Particles& p, const Plate& plate, const ContactStats& s, double gx, double gy, double gz = 0.0);

// Elastic energy stored in the normal springs of the listed pairs, the walls and the plate (J).
double normal_elastic_energy(ContactLaw law, const Particles& p, const NeighbourList& list, const Walls& walls,
                             const Plate& plate);

}  // namespace swelldem::dem
