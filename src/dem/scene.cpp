#include "swelldem/dem/scene.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "swelldem/dem/contact_laws.hpp"
#include "swelldem/dem/resources.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/input_file.hpp"
#include "swelldem/io/number.hpp"

namespace swelldem::dem {
namespace {

using Member = std::variant<int Scene::*, long Scene::*, std::uint64_t Scene::*, double Scene::*, ContactLaw Scene::*,
                            Driver Scene::*>;

constexpr KeyStage kDep = KeyStage::deposition, kLoad = KeyStage::loading, kSwell = KeyStage::swelling;

struct Field {
  const char* key;
  Member member;
  KeyStage stage;       // the phase that reads it
  const char* comment;  // unit and meaning, written by to_toml
};

// The names of a registry (contact laws or drivers), for a field of that type.
template <class T>
T from_name(std::string_view name) {
  if constexpr (std::is_same_v<T, ContactLaw>)
    return contact_law_from_name(name);
  else
    return driver_from_name(name);
}
template <class T>
constexpr bool is_named = std::is_same_v<T, ContactLaw> || std::is_same_v<T, Driver>;

// Every key of a scene file, in file order.
const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      {"dimension", &Scene::dimension, kDep,
       "2: the paper's layer of spheres between two walls `width` apart (the default); 3: spheres in a vertical "
       "cylinder of inner diameter `width`, flat floor, loaded top plate"},
      {"n_particles", &Scene::n_particles, kDep, "number of spheres"},
      {"d_min", &Scene::d_min, kDep, "m, smallest diameter (uniform distribution)"},
      {"d_max", &Scene::d_max, kDep, "m, largest diameter"},
      {"seed", &Scene::seed, kDep, "packing seed (radii and initial cloud, std::mt19937_64)"},
      {"rho", &Scene::rho, kDep, "kg/m^3, particle density (constant: mass grows with volume)"},
      {"mu", &Scene::mu, kLoad, "particle-particle friction coefficient (Coulomb cap)"},
      {"mu_wall", &Scene::mu_wall, kLoad, "particle-wall and particle-plate friction coefficient"},
      {"nu", &Scene::nu, kDep, "Poisson ratio; tangential stiffness k_t = 2(1-nu)/(2-nu) k_n"},
      {"contact_law", &Scene::contact_law, kDep, "contact law: \"hertz_mindlin\" (k in N/m^2) or \"linear\" (k in N/m)"},
      {"k0", &Scene::k0, kLoad, "N/m^2, particle stiffness at x = 0 (eq. 2); Table 1 prints 4.29, read as 4.29e8 (docs/model.md)"},
      {"beta_k", &Scene::beta_k, kSwell, "k(inf)/k0, eq. 2, in (0, 1]"},
      {"gamma_k", &Scene::gamma_k, kSwell, "softening rate of eq. 2, >= 0"},
      {"k_wall", &Scene::k_wall, kLoad, "N/m^2, stiffness of the rigid walls and plate (not softening); 0 => k0"},
      {"alpha_r", &Scene::alpha_r, kSwell, "swelling coefficient of eq. 1 (volume ratio 1 + alpha_r x)"},
      {"x_max", &Scene::x_max, kSwell, "asymptotic x of eq. 3 (fraction, 0.5 = 50 % water content)"},
      {"width", &Scene::width, kDep, "m, distance between the left and right walls"},
      {"gravity", &Scene::gravity, kDep, "m/s^2, downward"},
      {"force", &Scene::force, kLoad, "N, constant downward force on the top plate (> 0)"},
      {"plate_mass", &Scene::plate_mass, kLoad, "kg, top plate mass; 0 => one particle layer (width/d_mean spheres of d_mean)"},
      {"driver", &Scene::driver, kSwell, "\"rate\" (x from eq. 3 over `steps`) or \"quasi_static\" (x increments + relaxation)"},
      {"steps", &Scene::steps, kSwell, "rate driver: number of swelling steps; x follows eq. 3 in the step count"},
      {"x_end_fraction", &Scene::x_end_fraction, kSwell, "rate driver: x(steps)/x_max; tau = steps / ln(1/(1 - x_end_fraction))"},
      {"curve_points", &Scene::curve_points, kSwell, "recorded curve points, uniformly spaced in x (plus x = 0)"},
      {"qs_tolerance", &Scene::qs_tolerance, kSwell,
       "quasi-static driver: a relaxation ends when the unbalanced-force ratio is below this and the plate's travel "
       "over the last qs_check_every steps is below this times its largest travel since the last growth (at least "
       "h dr/r of the x increment)"},
      {"qs_max_steps", &Scene::qs_max_steps, kSwell, "quasi-static driver: steps allowed per x increment"},
      {"qs_max_growth", &Scene::qs_max_growth, kSwell,
       "quasi-static driver: radius growth per increment at most this fraction of the mean contact overlap "
       "(larger increments jolt the packing: the growth, not the load, would set the overlaps)"},
      {"qs_curve_tolerance", &Scene::qs_curve_tolerance, kSwell,
       "quasi-static driver: 0 = increments x_end/curve_points; > 0 = adaptive, keeping dh/h0's deviation from a "
       "straight-line extrapolation near this value"},
      {"qs_check_every", &Scene::qs_check_every, kSwell,
       "quasi-static driver: steps between two checks of the unbalanced-force ratio and the plate's travel (a "
       "relaxation lasts a multiple of this)"},
      {"qs_local_damping", &Scene::qs_local_damping, kSwell,
       "quasi-static driver: Cundall local damping during the swelling relaxations, in [0, 1); < 0 = local_damping"},
      {"restitution", &Scene::restitution, kDep, "normal restitution coefficient of the viscous contact damping (1 = none)"},
      {"local_damping", &Scene::local_damping, kDep, "Cundall local non-viscous damping coefficient in [0, 1) (0 = none)"},
      {"dt_safety", &Scene::dt_safety, kDep, "time step dt = dt_safety * sqrt(m_min / k_n,max), re-estimated every step"},
      {"dt", &Scene::dt, kDep, "s, fixed time step when > 0 (convergence studies); 0 = adaptive"},
      {"dt_floor_overlap", &Scene::dt_floor_overlap, kDep,
       "k_n,max is never taken below the stiffest wall contact's k_n at this overlap (fraction of r_min)"},
      {"skin", &Scene::skin, kSwell, "Verlet-list skin, fraction of d_max (list rebuilt when motion + growth > skin/2)"},
      {"overlap_guard", &Scene::overlap_guard, kSwell, "stop when an overlap exceeds this fraction of the smaller radius"},
      {"cloud_spacing", &Scene::cloud_spacing, kDep, "initial lattice cell in units of d_max (> 1: no overlap)"},
      {"deposition_friction", &Scene::deposition_friction, kDep,
       "friction coefficient during the deposition only (lower = denser packing); mu and mu_wall from the loading on"},
      {"deposition_gravity", &Scene::deposition_gravity, kDep,
       "gravity multiplier during the deposition (>= 1): the packing settles sqrt(deposition_gravity) times sooner, "
       "its self-weight stays far below any plate force; the loading ramps it back to 1"},
      {"deposition_stiffness", &Scene::deposition_stiffness, kDep,
       "N/m^2 (N/m linear), stiffness of every body during the deposition (0 = k0); the loading ramps it "
       "geometrically to k0 and k_wall, so packings deposited once serve any k0"},
      {"deposition_tolerance", &Scene::deposition_tolerance, kDep, "unbalanced-force ratio ending the deposition"},
      {"settle_tolerance", &Scene::settle_tolerance, kLoad, "unbalanced-force ratio defining the equilibrium under F (h0)"},
      {"settle_max_steps", &Scene::settle_max_steps, kSwell, "steps allowed for the deposition and for the equilibrium"},
      {"load_steps", &Scene::load_steps, kLoad, "steps over which F is ramped from 0 (and the stiffness from deposition_stiffness to k0) once the plate is placed"},
  };
  return f;
}

// A key of the 3D cell is written only for a 3D scene (a 2D scene's files stay as they were).
bool written(const Scene& s, const Field& f) { return s.dimension == 3 || std::string_view(f.key) != "dimension"; }

const Field* find_field(std::string_view key) {
  for (const auto& f : fields())
    if (key == f.key) return &f;
  return nullptr;
}

std::string known_keys() {
  std::string s;
  for (const auto& f : fields()) s += (s.empty() ? "" : ", ") + std::string(f.key);
  return s;
}

Location location_of(const std::string& file, const toml::source_region& src, const std::string& key) {
  return Location{file, static_cast<long>(src.begin.line), static_cast<long>(src.begin.column), key};
}

// Sets one field from a TOML node, refusing a wrong type with the node's location.
void assign(Scene& s, const Field& f, const toml::node& node, const std::string& file) {
  const Location where = location_of(file, node.source(), f.key);
  std::visit(
      [&](auto m) {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (is_named<T>) {
          if (!node.is_string()) throw InputError(where, fmt::format("'{}' must be a quoted name", f.key));
          try {
            s.*m = from_name<T>(*node.value<std::string>());
          } catch (const InputError& e) {
            throw InputError(where, e.what());
          }
        } else if constexpr (std::is_same_v<T, double>) {
          if (!node.is_number()) throw InputError(where, fmt::format("'{}' must be a number", f.key));
          s.*m = *node.value<double>();
          if (const auto why = io::real_problem(s.*m)) throw InputError(where, fmt::format("'{}': {}", f.key, *why));
        } else {
          if (!node.is_integer()) throw InputError(where, fmt::format("'{}' must be an integer", f.key));
          const std::int64_t v = *node.value<std::int64_t>();
          if (v < 0 || static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
            throw InputError(where, fmt::format("'{}' = {} is out of range", f.key, v));
          s.*m = static_cast<T>(v);
        }
      },
      f.member);
}

// A --set value through the one conversion of every number (io/number.hpp), in the range of its key's type.
template <class T>
T parse_number(std::string_view text, const std::string& key) {
  std::string why;
  std::optional<T> v;
  if constexpr (std::is_floating_point_v<T>) {
    v = io::to_real(text, &why);
  } else if constexpr (std::is_unsigned_v<T>) {
    if (const auto u = io::to_unsigned(text, std::numeric_limits<T>::max(), &why)) v = static_cast<T>(*u);
  } else {
    if (const auto i = io::to_integer(text, std::numeric_limits<T>::lowest(), std::numeric_limits<T>::max(), &why))
      v = static_cast<T>(*i);
  }
  if (v) return *v;
  if (!std::is_floating_point_v<T> && why.find(" from ") != std::string::npos)
    throw InputError(fmt::format("--set {}={}: {} is out of range for {} ({})", key, text, text, key, why));
  throw InputError(fmt::format("--set {}={}: '{}' is not a valid value for {}: {}", key, text, text, key, why));
}

std::string format_value(const Scene& s, const Field& f) {
  return std::visit(
      [&](auto m) -> std::string {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (is_named<T>)
          return fmt::format("\"{}\"", to_string(s.*m));
        else if constexpr (std::is_same_v<T, double>) {
          std::string t = fmt::format("{}", s.*m);  // shortest round-trip form
          if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
          return t;
        } else
          return fmt::format("{}", s.*m);
      },
      f.member);
}

Scene from_table(const toml::table& root, const std::string& file, SceneSources* sources = nullptr) {
  Scene s;
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    const Field* f = find_field(k);
    if (f == nullptr)
      throw InputError(location_of(file, key.source(), k),
                       fmt::format("unknown scene key '{}'; known keys: {}", k, known_keys()));
    assign(s, *f, node, file);
    if (sources != nullptr) (*sources)[k] = {KeyOrigin::scene_file, location_of(file, key.source(), k)};
  }
  return s;
}

// A folder, a pipe or a missing file is refused by name before toml++ sees it: toml++ reads a folder
// as an empty file, which would run on the defaults.
toml::table parse_scene_file(const std::string& path) {
  const std::string text = io::read_input_file(path, "scene file");
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(location_of(path, e.source(), ""), fmt::format("TOML syntax error: {}", e.description()));
  }
}

// The place of the scene key that a refusal names first (as a whole word).
const Location* source_named_in(const std::string& message, const SceneSources& sources) {
  auto word_at = [&](std::size_t i, std::size_t n) {
    auto part = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    return (i == 0 || !part(message[i - 1])) && (i + n == message.size() || !part(message[i + n]));
  };
  const Location* best = nullptr;
  std::size_t best_at = std::string::npos;
  for (const auto& [key, source] : sources)
    for (auto i = message.find(key); i != std::string::npos && i < best_at; i = message.find(key, i + 1))
      if (word_at(i, key.size())) {
        best = &source.where;
        best_at = i;
        break;
      }
  return best;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name) {
  try {
    const toml::table root = toml::parse(text, name);
    return from_table(root, name);
  } catch (const toml::parse_error& e) {
    throw InputError(location_of(name, e.source(), ""), fmt::format("TOML syntax error: {}", e.description()));
  }
}

Scene load_scene(const std::string& path) { return from_table(parse_scene_file(path), path); }

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides, SceneSources* sources) {
  Scene scene = from_table(parse_scene_file(path), path, sources);
  for (const auto& kv : overrides) {
    set_override(scene, kv);
    std::string key = kv.substr(0, kv.find('='));
    key.erase(std::remove_if(key.begin(), key.end(), [](unsigned char c) { return std::isspace(c); }), key.end());
    if (sources != nullptr) (*sources)[key] = {KeyOrigin::set_option, Location{"--set " + kv, 0, 0, ""}};
  }
  return scene;
}

void set_override(Scene& s, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected key=value (e.g. --set force=5)", kv));
  std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  auto trim = [](std::string& t) {
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.erase(t.begin());
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  };
  trim(key);
  trim(value);
  const Field* f = find_field(key);
  if (f == nullptr) throw InputError(fmt::format("--set {}: unknown scene key '{}'; known keys: {}", kv, key, known_keys()));
  std::visit(
      [&](auto m) {
        using T = std::remove_cvref_t<decltype(s.*m)>;
        if constexpr (is_named<T>) {
          if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
          s.*m = from_name<T>(value);
        } else {
          s.*m = parse_number<T>(value, key);
        }
      },
      f->member);
}

std::string to_toml(const Scene& s) {
  std::string t =
      "# swelldem DEM oedometer scene (paper Table 1 defaults). SI units; one key per parameter.\n"
      "# Every key can be overridden on the command line: swelldem simulate --set key=value\n\n";
  for (const auto& f : fields())
    if (written(s, f)) t += fmt::format("{} = {}  # {}\n", f.key, format_value(s, f), f.comment);
  return t;
}

nlohmann::json to_json(const Scene& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : fields())
    if (written(s, f)) std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(s.*m)>;
          if constexpr (is_named<T>)
            j[f.key] = std::string(to_string(s.*m));
          else
            j[f.key] = s.*m;
        },
        f.member);
  return j;
}

Scene scene_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(Location{file, 0, 0, "scene"}, "the scene must be a JSON object");
  for (const auto& [key, value] : j.items())
    if (find_field(key) == nullptr)
      throw InputError(Location{file, 0, 0, "scene." + key}, fmt::format("unknown scene key '{}'", key));
  Scene s;
  for (const auto& f : fields()) {
    const Location where{file, 0, 0, std::string("scene.") + f.key};
    if (!j.contains(f.key) && !written(Scene{}, f)) continue;  // a 2D scene: the default
    if (!j.contains(f.key)) throw InputError(where, fmt::format("the scene lacks the key '{}'", f.key));
    const nlohmann::json& v = j.at(f.key);
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(s.*m)>;
          if constexpr (is_named<T>) {
            if (!v.is_string()) throw InputError(where, "must be a name (string)");
            try {
              s.*m = from_name<T>(v.get<std::string>());
            } catch (const InputError& e) {
              throw InputError(where, e.what());
            }
          } else if constexpr (std::is_same_v<T, double>) {
            if (!v.is_number()) throw InputError(where, "must be a number");
            s.*m = v.get<double>();
          } else {
            if (!v.is_number_unsigned() || v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
              throw InputError(where, "must be a non-negative integer in range");
            s.*m = static_cast<T>(v.get<std::uint64_t>());
          }
        },
        f.member);
  }
  return s;
}

std::vector<KeyDifference> differing_keys(const Scene& a, const Scene& b, KeyStage stage) {
  std::vector<KeyDifference> out;
  for (const auto& f : fields()) {
    if (f.stage != stage) continue;
    const bool differ = std::visit([&](auto m) { return !(a.*m == b.*m); }, f.member);
    if (differ) out.push_back({f.key, format_value(a, f), format_value(b, f)});
  }
  return out;
}

double plate_area(const Scene& s) {
  return s.dimension == 3 ? 0.25 * std::numbers::pi * s.width * s.width : s.width * 0.5 * (s.d_min + s.d_max);
}

double layer_particles(const Scene& s) {
  const double per_diameter = s.width / (0.5 * (s.d_min + s.d_max));
  return s.dimension == 3 ? 0.25 * std::numbers::pi * per_diameter * per_diameter : per_diameter;
}

double deposition_stiffness(const Scene& s) {
  return s.deposition_stiffness > 0 ? s.deposition_stiffness : s.k0;
}

// Every step count is bounded before work starts, as the memory is (check_memory): one phase of a
// run may take at most kMaxParticleSteps particle-steps (n_particles times its steps), far more than
// any run of the paper (407 particles, 800 000 steps: 3.3e8), above every scene the memory bound
// allows with the default step counts (2.3 million particles, 2e6 settling steps), and still a run
// that ends.
constexpr double kMaxParticleSteps = 1e13;

static void check_work(const Scene& s) {
  const double n = std::max(1, s.n_particles);
  for (const auto& [key, count] : {std::pair<const char*, long>{"steps", s.steps}, {"qs_max_steps", s.qs_max_steps},
                                   {"settle_max_steps", s.settle_max_steps}, {"load_steps", s.load_steps},
                                   {"qs_check_every", s.qs_check_every}})
    if (n * static_cast<double>(count) > kMaxParticleSteps)
      throw InputError(fmt::format("invalid scene: {} = {}: with {} particles one phase of the run would take {:.3g} "
                                   "particle-steps, more than the {:g} a run may take; use fewer {} (at most {:.0f})",
                                   key, count, s.n_particles, n * static_cast<double>(count), kMaxParticleSteps, key,
                                   std::floor(kMaxParticleSteps / n)));
}

static void check_values(const Scene& s) {
  auto need = [](bool ok, const std::string& why) {
    if (!ok) throw InputError("invalid scene: " + why);
  };
  if (!(s.force > 0.0) || !std::isfinite(s.force))
    throw InputError(fmt::format(
        "invalid scene: force = {} N: the top plate needs a downward force F > 0. With F = 0 the plate carries no "
        "load and the packing has no stable confined state (the paper does not run F = 0 for this reason); use a "
        "small force such as 0.01 N for virtually free swelling.",
        s.force));
  need(s.dimension == 2 || s.dimension == 3,
       fmt::format("dimension = {} must be 2 (the layer between two walls) or 3 (the cylinder)", s.dimension));
  need(s.n_particles >= 1, fmt::format("n_particles = {} must be >= 1", s.n_particles));
  need(s.d_min > 0 && s.d_max >= s.d_min && std::isfinite(s.d_max),
       fmt::format("diameters d_min = {} m, d_max = {} m: need 0 < d_min <= d_max", s.d_min, s.d_max));
  need(s.rho > 0 && std::isfinite(s.rho), fmt::format("rho = {} must be > 0", s.rho));
  need(s.mu >= 0 && s.mu_wall >= 0, fmt::format("mu = {}, mu_wall = {} must be >= 0", s.mu, s.mu_wall));
  kappa(s.nu);
  need(s.k0 > 0 && std::isfinite(s.k0), fmt::format("k0 = {} must be > 0", s.k0));
  need(s.beta_k > 0 && s.beta_k <= 1, fmt::format("beta_k = {} must be in (0, 1]", s.beta_k));
  need(s.gamma_k >= 0 && std::isfinite(s.gamma_k), fmt::format("gamma_k = {} must be >= 0", s.gamma_k));
  need(s.k_wall >= 0 && std::isfinite(s.k_wall), fmt::format("k_wall = {} must be >= 0 (0 => k0)", s.k_wall));
  need(s.alpha_r >= 0 && std::isfinite(s.alpha_r), fmt::format("alpha_r = {} must be >= 0", s.alpha_r));
  need(s.x_max >= 0 && std::isfinite(s.x_max), fmt::format("x_max = {} must be >= 0", s.x_max));
  need(s.width > s.d_max, fmt::format("width = {} m must exceed d_max = {} m", s.width, s.d_max));
  need(s.gravity >= 0 && std::isfinite(s.gravity), fmt::format("gravity = {} must be >= 0", s.gravity));
  need(s.plate_mass >= 0 && std::isfinite(s.plate_mass), fmt::format("plate_mass = {} must be >= 0", s.plate_mass));
  need(s.steps >= 1, fmt::format("steps = {} must be >= 1", s.steps));
  need(s.x_end_fraction > 0 && s.x_end_fraction < 1,
       fmt::format("x_end_fraction = {} must be in (0, 1) (eq. 3 reaches x_max only as t -> inf)", s.x_end_fraction));
  need(s.curve_points >= 1, fmt::format("curve_points = {} must be >= 1", s.curve_points));
  need(s.qs_tolerance > 0 && s.qs_max_steps >= 1, "qs_tolerance must be > 0 and qs_max_steps >= 1");
  need(s.qs_max_growth > 0 && std::isfinite(s.qs_max_growth), "qs_max_growth must be > 0");
  need(s.qs_curve_tolerance >= 0 && std::isfinite(s.qs_curve_tolerance), "qs_curve_tolerance must be >= 0");
  need(s.qs_check_every >= 1, "qs_check_every must be >= 1");
  need(s.qs_local_damping < 1 && std::isfinite(s.qs_local_damping),
       fmt::format("qs_local_damping = {} must be < 1 (< 0 = local_damping)", s.qs_local_damping));
  need(s.restitution > 0 && s.restitution <= 1, fmt::format("restitution = {} must be in (0, 1]", s.restitution));
  need(s.local_damping >= 0 && s.local_damping < 1,
       fmt::format("local_damping = {} must be in [0, 1)", s.local_damping));
  need(s.dt_safety > 0 && std::isfinite(s.dt_safety), fmt::format("dt_safety = {} must be > 0", s.dt_safety));
  need(s.dt >= 0 && std::isfinite(s.dt), fmt::format("dt = {} must be >= 0 (0 = adaptive)", s.dt));
  need(s.dt_floor_overlap > 0 && s.dt_floor_overlap < 1, "dt_floor_overlap must be in (0, 1)");
  need(s.skin > 0 && s.skin <= 2, fmt::format("skin = {} must be in (0, 2] (fraction of d_max)", s.skin));
  need(s.overlap_guard > 0 && s.overlap_guard <= 1.5, "overlap_guard must be in (0, 1.5]");
  need(s.cloud_spacing > 1, fmt::format("cloud_spacing = {} must be > 1 (no initial overlap)", s.cloud_spacing));
  need(s.deposition_friction >= 0 && std::isfinite(s.deposition_friction), "deposition_friction must be >= 0");
  need(s.deposition_gravity >= 1 && std::isfinite(s.deposition_gravity),
       fmt::format("deposition_gravity = {} must be >= 1", s.deposition_gravity));
  need(s.deposition_stiffness >= 0 && std::isfinite(s.deposition_stiffness),
       fmt::format("deposition_stiffness = {} must be >= 0 (0 = k0)", s.deposition_stiffness));
  need(s.deposition_tolerance > 0 && s.settle_tolerance > 0, "deposition_tolerance and settle_tolerance must be > 0");
  need(s.settle_max_steps >= 1 && s.load_steps >= 1, "settle_max_steps and load_steps must be >= 1");
  check_memory(s);  // needs valid diameters
  check_work(s);
}

void validate(const Scene& s, const SceneSources& sources) {
  try {
    check_values(s);
  } catch (const InputError& e) {
    const Location* where = e.where().file.empty() ? source_named_in(e.what(), sources) : nullptr;
    if (where == nullptr) throw;
    throw InputError(*where, e.what());
  }
}

void check_seed_span(const Scene& scene, std::uint64_t count, const std::string& what) {
  constexpr std::uint64_t largest = std::numeric_limits<std::uint64_t>::max();
  if (count > 1 && scene.seed > largest - (count - 1))
    throw InputError(fmt::format("{}: {} seeds from seed = {} pass the largest seed {}; give a smaller seed", what,
                                 count, scene.seed, largest));
}

KeySource option_source(const std::string& option) { return {KeyOrigin::command_option, Location{option, 0, 0, ""}}; }

Scene with_softening(Scene scene, const SofteningLaw& law) {
  scene.k0 = law.k0;
  scene.beta_k = law.beta_k;
  scene.gamma_k = law.gamma_k;
  return scene;
}

}  // namespace swelldem::dem
