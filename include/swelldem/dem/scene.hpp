// dem/scene.hpp — every parameter of one DEM oedometer run, in SI.
//
// A scene is one TOML file (data/scenes/oedometer.toml holds every key with
// its unit and the paper's Table 1 defaults) plus `--set key=value`
// overrides. Keys are flat (the field names below) so that a key in the file,
// on the command line and in summary.json is the same word. Unknown keys and
// wrongly typed values are refused with file, line and column; the contact law
// and the driver are names from their registries (contact_laws.hpp,
// drivers.hpp) and enums past the file boundary. Values are checked by
// validate() (called by every run), which explains each refusal (e.g. why F
// must be > 0). Every key belongs to the phase of a run that reads it
// (KeyStage), which is what decides whether a stored packing fits a scene.
// The key `dimension` (2 or 3) chooses the paper's 2D layer (the default) or the 3D cylinder; it is
// written (to_toml, to_json) only when it is 3, so a 2D scene's files are those of a 2D-only swelldem.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "swelldem/dem/contact_laws.hpp"
#include "swelldem/dem/drivers.hpp"
#include "swelldem/error.hpp"
#include "swelldem/material.hpp"

namespace swelldem::dem {

struct Scene {
  // --- the cell ---
  int dimension = 2;  // 2: the paper's layer between two walls `width` apart; 3: a cylinder of diameter `width`
  // --- particles (paper Table 1) ---
  int n_particles = 407;
  double d_min = 625e-6, d_max = 800e-6;  // m, diameters uniform in [d_min, d_max]
  std::uint64_t seed = 1;                 // packing seed (radii and initial cloud)
  double rho = 1300;                      // kg/m³, constant: mass grows with volume
  double mu = 0.8;                        // particle-particle friction
  double mu_wall = 0.8;                   // particle-wall and particle-plate friction
  double nu = 0.3;                        // Poisson ratio, kappa = 2(1-nu)/(2-nu)
  ContactLaw contact_law = ContactLaw::hertz_mindlin;
  // --- material laws, eqs. 1-3 ---
  double k0 = 4.29e8;     // N/m² (N/m for the linear law), eq. 2
  double beta_k = 0.01;   // eq. 2
  double gamma_k = 12;    // eq. 2
  double k_wall = 0;      // N/m², rigid walls and plate; 0 => k0 (walls do not soften)
  double alpha_r = 1;     // eq. 1
  double x_max = 0.5;     // eq. 3
  // --- box and load ---
  double width = 16e-3;   // m, distance between the side walls (3D: the cylinder's inner diameter)
  double gravity = 9.81;  // m/s², downward
  double force = 0.5;     // N, constant downward force on the top plate (> 0)
  double plate_mass = 0;  // kg; 0 => the mass of one particle layer (width / mean diameter particles)
  // --- driver ---
  Driver driver = Driver::rate;  // rate: eq. 3 over `steps`; quasi_static: x increments + relaxations
  long steps = 800000;          // rate driver: swelling steps; x follows eq. 3 in the step count
  double x_end_fraction = 0.99; // rate driver: x(steps) = x_end_fraction * x_max, i.e. tau = steps / ln(1/(1-f))
  int curve_points = 100;       // curve points, uniformly spaced in x (plus x = 0)
  double qs_tolerance = 1e-4;   // quasi-static driver: unbalanced-force ratio ending each relaxation
  long qs_max_steps = 200000;   // quasi-static driver: steps allowed per increment
  double qs_max_growth = 0.5;   // quasi-static driver: radius growth per increment <= this x mean overlap
  double qs_curve_tolerance = 0;  // quasi-static driver: 0 = fixed increments; > 0 = adaptive (see drivers.hpp)
  long qs_check_every = 100;    // quasi-static driver: steps between two checks of the relaxation criterion
  double qs_local_damping = -1;  // quasi-static driver: local damping during the relaxations; < 0 = local_damping
  // --- dissipation and time step ---
  double restitution = 0.5;     // normal viscous contact damping, set by the restitution coefficient (1 = none)
  double local_damping = 0.3;   // Cundall local non-viscous damping coefficient (0 = none)
  double dt_safety = 0.3;       // dt = dt_safety * sqrt(m_min / k_n,max)
  double dt = 0;                // s; > 0 fixes the time step (convergence studies); 0 = adaptive
  double dt_floor_overlap = 0.002;  // k_n,max is never taken below k_n at this overlap (fraction of r_min)
  double skin = 0.15;           // Verlet skin, fraction of d_max
  double overlap_guard = 0.9;   // stop when an overlap exceeds this fraction of the smaller radius
  // --- preparation ---
  double cloud_spacing = 1.05;      // initial lattice cell, in units of d_max (> 1: no overlap)
  double deposition_friction = 0;  // friction (particles and walls) during the deposition only; mu afterwards
  double deposition_gravity = 16;     // gravity multiplier during the deposition; the loading ramps it to 1
  double deposition_stiffness = 0;    // N/m² (N/m linear): every body's stiffness during the deposition (0 = k0);
                                      // the loading ramps it to k0 and k_wall
  double deposition_tolerance = 2e-2;  // unbalanced-force ratio ending the deposition (the loading settles it further)
  double settle_tolerance = 1e-4;   // unbalanced-force ratio defining the equilibrium under F (h0)
  long settle_max_steps = 2000000;  // steps allowed for each of deposition and equilibrium
  long load_steps = 12000;          // steps over which F is ramped from 0 once the plate is placed
};

// The phase of a run that reads a key. A stored packing fits a scene whose deposition keys are
// the packing's; loading keys that differ are applied by loading the deposited packing again;
// swelling keys (and keys that never change a result, such as the Verlet skin) are free.
enum class KeyStage { deposition, loading, swelling };

struct KeyDifference {
  std::string key;
  std::string a, b;  // the two values as a scene file writes them
};
// Keys of `stage` whose values differ between a and b, in file order.
std::vector<KeyDifference> differing_keys(const Scene& a, const Scene& b, KeyStage stage);

// The area the plate presses on (m²) per the cell: width times one mean diameter for the 2D layer
// (one particle thick), pi width²/4 for the cylinder. A stress p is the force p times this area.
double plate_area(const Scene& scene);
// The spheres of one particle layer of mean diameter under the plate: width / d_mean in 2D,
// (pi/4) (width / d_mean)² in 3D (the default plate mass is theirs).
double layer_particles(const Scene& scene);

// The stiffness every body has during the deposition: deposition_stiffness, or k0 when it is 0.
double deposition_stiffness(const Scene& scene);

// The scene with the stiffness law's parameters k0, beta_k, gamma_k (eq. 2) replaced by `law`'s:
// how fitted or drawn parameters enter a scene.
Scene with_softening(Scene scene, const SofteningLaw& law);

// Refuses `count` packings of `scene` whose seeds scene.seed, ..., scene.seed + count - 1 would
// pass the largest seed (and wrap around to reuse seed 0): InputError naming `what` (the option
// or the run that asks for them).
void check_seed_span(const Scene& scene, std::uint64_t count, const std::string& what);

// Where a key's value came from: its place in a scene or packing file, a --set override, or an
// option of the command (--force, --driver, ...), whose name is the Location's file.
enum class KeyOrigin { scene_file, packing_file, set_option, command_option };
struct KeySource {
  KeyOrigin origin = KeyOrigin::scene_file;
  Location where;  // file:line:column and key, or "--set key=value", or the option
};
// The source of a value a command option set: {command_option, Location{option}}.
KeySource option_source(const std::string& option);
using SceneSources = std::map<std::string, KeySource>;

Scene load_scene(const std::string& path);                         // TOML; unknown key => InputError with line
// The file, then each "key=value" override in order (what every command does with --set). With
// `sources`, records where each key was set, for validate().
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides, SceneSources* sources = nullptr);
Scene parse_scene(const std::string& toml_text, const std::string& name);  // the same from text
void set_override(Scene& scene, const std::string& key_eq_value);   // "--set key=value"; unknown key => InputError
std::string to_toml(const Scene& scene);                           // round-trips through load_scene
nlohmann::json to_json(const Scene& scene);
// The inverse of to_json (every key required); `file` names the source in messages.
Scene scene_from_json(const nlohmann::json& j, const std::string& file);
// Refuses invalid values with an explanation (F <= 0, d_min > d_max, ...). With the sources of
// load_scene, the refusal carries the place of the first key its message names (file:line:column).
void validate(const Scene& scene, const SceneSources& sources = {});

}  // namespace swelldem::dem
