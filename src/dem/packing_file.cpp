// Packing files: JSON text written and read back exactly (see packing_file.hpp).
#include "swelldem/dem/packing_file.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "swelldem/error.hpp"
#include "swelldem/io/input_file.hpp"
#include "swelldem/io/number.hpp"

namespace swelldem::dem {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "swelldem-packing";
constexpr int kVersion = 1;
constexpr const char* kWalls[4] = {"left", "right", "bottom", "plate"};

// A state's particles: in 3D also z, vz and the spin about x and y (omega is the spin about z).
json particles_json(const Particles& p) {
  json j = {{"x", p.x}, {"y", p.y}, {"vx", p.vx}, {"vy", p.vy}, {"omega", p.omega}, {"r", p.r}, {"k", p.k}};
  if (p.dimension == 3) {
    j["z"] = p.z;
    j["vz"] = p.vz;
    j["omega_x"] = p.omega_x;
    j["omega_y"] = p.omega_y;
  }
  return j;
}

json state_json(const EngineState& s) {
  const Particles& p = s.particles;
  const std::size_t width = p.dimension == 3 ? 3 : 1;  // history values per contact (x y z in 3D)
  json walls = json::object();
  for (std::size_t w = 0; w < 4; ++w) {
    json i = json::array(), ft = json::array();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto h = s.wall_ft[w].begin() + static_cast<long>(width * k);
      if (std::any_of(h, h + static_cast<long>(width), [](double f) { return f != 0.0; })) {
        i.push_back(k);
        for (std::size_t c = 0; c < width; ++c) ft.push_back(h[static_cast<long>(c)]);
      }
    }
    walls[kWalls[w]] = {{"i", i}, {"ft", ft}};
  }
  return {{"time", s.time},
          {"steps", s.steps},
          {"particles", particles_json(p)},
          {"plate",
           {{"active", s.plate.active}, {"y", s.plate.y}, {"v", s.plate.v}, {"mass", s.plate.mass}, {"load", s.plate.load}}},
          {"pairs", {{"i", s.pair_i}, {"j", s.pair_j}, {"ft", s.pair_ft}}},
          {"walls", walls}};
}

// Reading: every access goes through these, which name the JSON path of what is wrong.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(Location{file_, 0, 0, path}, what);
  }
  const json& member(const json& obj, const std::string& path, const char* key) const {
    if (!obj.is_object()) fail(path, "must be a JSON object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(path, fmt::format("lacks the key '{}'", key));
    return *it;
  }
  double number(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (!v.is_number()) fail(path + "." + key, "must be a finite number");
    if (const auto why = io::real_problem(v.get<double>())) fail(path + "." + key, *why);
    return v.get<double>();
  }
  long count(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > (1ULL << 62)) fail(path + "." + key, "must be a count >= 0");
    return static_cast<long>(v.get<std::uint64_t>());
  }
  std::vector<double> numbers(const json& obj, const std::string& path, const char* key, std::size_t n) const {
    const json& v = member(obj, path, key);
    const std::string here = path + "." + key;
    if (!v.is_array() || v.size() != n) fail(here, fmt::format("must be an array of {} numbers", n));
    std::vector<double> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!v[i].is_number()) fail(fmt::format("{}[{}]", here, i), "must be a finite number");
      if (const auto why = io::real_problem(v[i].get<double>())) fail(fmt::format("{}[{}]", here, i), *why);
      out.push_back(v[i].get<double>());
    }
    return out;
  }
  // Indices < n, strictly increasing when `ascending`.
  std::vector<std::int32_t> indices(const json& obj, const std::string& path, const char* key, std::size_t n) const {
    const json& v = member(obj, path, key);
    const std::string here = path + "." + key;
    if (!v.is_array()) fail(here, "must be an array of particle indices");
    std::vector<std::int32_t> out;
    for (std::size_t c = 0; c < v.size(); ++c) {
      if (!v[c].is_number_unsigned() || v[c].get<std::uint64_t>() >= n)
        fail(fmt::format("{}[{}]", here, c), fmt::format("must be a particle index below {}", n));
      out.push_back(static_cast<std::int32_t>(v[c].get<std::uint64_t>()));
    }
    return out;
  }

  EngineState state(const json& j, const std::string& path, const Scene& scene) const {
    EngineState s;
    const std::size_t n = static_cast<std::size_t>(scene.n_particles);
    s.time = number(j, path, "time");
    s.steps = count(j, path, "steps");
    const json& pj = member(j, path, "particles");
    const std::string pp = path + ".particles";
    const auto x = numbers(pj, pp, "x", n), y = numbers(pj, pp, "y", n), vx = numbers(pj, pp, "vx", n),
               vy = numbers(pj, pp, "vy", n), omega = numbers(pj, pp, "omega", n), r = numbers(pj, pp, "r", n),
               k = numbers(pj, pp, "k", n);
    const bool three = scene.dimension == 3;
    std::vector<double> z, vz, wx, wy;
    if (three) z = numbers(pj, pp, "z", n), vz = numbers(pj, pp, "vz", n), wx = numbers(pj, pp, "omega_x", n),
               wy = numbers(pj, pp, "omega_y", n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!(r[i] > 0)) fail(fmt::format("{}.r[{}]", pp, i), "a radius must be > 0");
      if (!(k[i] > 0)) fail(fmt::format("{}.k[{}]", pp, i), "a stiffness must be > 0");
      // mass and inertia as the preparation made them
      if (three) s.particles.add(x[i], y[i], z[i], r[i], scene.rho, k[i]);
      else s.particles.add(x[i], y[i], r[i], scene.rho, k[i]);
      s.particles.vx[i] = vx[i];
      s.particles.vy[i] = vy[i];
      s.particles.omega[i] = omega[i];
      if (three) s.particles.vz[i] = vz[i], s.particles.omega_x[i] = wx[i], s.particles.omega_y[i] = wy[i];
    }
    const json& plate = member(j, path, "plate");
    const json& active = member(plate, path + ".plate", "active");
    if (!active.is_boolean()) fail(path + ".plate.active", "must be true or false");
    s.plate.active = active.get<bool>();
    s.plate.y = number(plate, path + ".plate", "y");
    s.plate.v = number(plate, path + ".plate", "v");
    s.plate.mass = number(plate, path + ".plate", "mass");
    s.plate.load = number(plate, path + ".plate", "load");
    if (s.plate.active && !(s.plate.mass > 0)) fail(path + ".plate.mass", "an active plate needs a mass > 0");
    inside_the_box(s, path, scene);
    const std::size_t width = three ? 3 : 1;  // history values per contact
    pairs(member(j, path, "pairs"), path + ".pairs", n, width, s);
    const json& walls = member(j, path, "walls");
    for (std::size_t w = 0; w < 4; ++w) {
      const std::string wp = path + ".walls." + kWalls[w];
      const json& wj = member(walls, path + ".walls", kWalls[w]);
      const auto i = indices(wj, wp, "i", n);
      const auto ft = numbers(wj, wp, "ft", width * i.size());
      s.wall_ft[w].assign(width * n, 0.0);
      for (std::size_t c = 0; c < i.size(); ++c) {
        if (c > 0 && i[c] <= i[c - 1]) fail(fmt::format("{}.i[{}]", wp, c), "indices must be strictly increasing");
        for (std::size_t v = 0; v < width; ++v) s.wall_ft[w][width * static_cast<std::size_t>(i[c]) + v] = ft[width * c + v];
      }
    }
    return s;
  }

  // A state the box can hold: every centre strictly between the side walls, above the bottom and,
  // with the plate on, below the plate (a centre beyond a wall is an overlap larger than the
  // radius, which no run makes and the contact laws do not describe).
  void inside_the_box(const EngineState& s, const std::string& path, const Scene& scene) const {
    const Particles& p = s.particles;
    if (s.plate.active && !(s.plate.y > 0)) fail(path + ".plate.y", "an active plate must be above the bottom (y > 0)");
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double R = 0.5 * scene.width;
      if (scene.dimension == 3 && !(std::hypot(p.x[i] - R, p.z[i] - R) < R))
        fail(fmt::format("{}.particles.x[{}]", path, i),
             fmt::format("particle {} at (x, z) = ({}, {}) m lies outside the cylinder (diameter width = {} m, axis "
                         "x = z = {} m)",
                         i, p.x[i], p.z[i], scene.width, R));
      const bool inside_x = p.x[i] > 0 && p.x[i] < scene.width;
      if (!inside_x)
        fail(fmt::format("{}.particles.x[{}]", path, i),
             fmt::format("particle {} at x = {} m lies outside the box (0 < x < width = {} m)", i, p.x[i], scene.width));
      if (!(p.y[i] > 0) || (s.plate.active && !(p.y[i] < s.plate.y)))
        fail(fmt::format("{}.particles.y[{}]", path, i),
             fmt::format("particle {} at y = {} m lies outside the box (0 < y{})", i, p.y[i],
                         s.plate.active ? fmt::format(" < plate y = {} m)", s.plate.y) : ")"));
    }
  }

  void pairs(const json& j, const std::string& path, std::size_t n, std::size_t width, EngineState& s) const {
    s.pair_i = indices(j, path, "i", n);
    s.pair_j = indices(j, path, "j", n);
    if (s.pair_j.size() != s.pair_i.size()) fail(path + ".j", "must have as many entries as i");
    s.pair_ft = numbers(j, path, "ft", width * s.pair_i.size());
    for (std::size_t c = 0; c < s.pair_i.size(); ++c) {
      const auto i = s.pair_i[c], jj = s.pair_j[c];
      if (!(i < jj)) fail(fmt::format("{}[{}]", path, c), "a pair needs i < j");
      if (c > 0 && !(s.pair_i[c - 1] < i || (s.pair_i[c - 1] == i && s.pair_j[c - 1] < jj)))
        fail(fmt::format("{}[{}]", path, c), "pairs must be sorted by (i, j) without repeats");
    }
  }

 private:
  std::string file_;
};

// Line and column of a byte offset, for a JSON syntax error.
Location place_of(const std::string& text, std::size_t byte, const std::string& name) {
  long line = 1, column = 1;
  for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return Location{name, line, column, ""};
}

// A number too large for a double ("number overflow parsing '1e999'") carries no byte offset: its
// place is that of the first occurrence of the number's text.
Location place_of_overflow(const std::string& text, const std::string& message, const std::string& name) {
  const auto open = message.find('\''), close = message.rfind('\'');
  if (open == std::string::npos || close <= open + 1) return Location{name, 0, 0, ""};
  const auto at = text.find(message.substr(open + 1, close - open - 1));
  return at == std::string::npos ? Location{name, 0, 0, ""} : place_of(text, at, name);
}

// validate() with each key placed at its JSON path, so a refused value names the file and the key.
void validate_stored_scene(const Scene& scene, const std::string& name) {
  SceneSources sources;
  const json keys = to_json(scene);
  for (auto it = keys.begin(); it != keys.end(); ++it) sources[it.key()] = {KeyOrigin::packing_file, Location{name, 0, 0, "scene." + it.key()}};
  try {
    validate(scene, sources);
  } catch (const InputError& e) {
    if (!e.where().file.empty()) throw;
    throw InputError(Location{name, 0, 0, "scene"}, e.what());
  }
}

}  // namespace

std::string packing_json(const Packing& p) {
  const json j = {{"format", kFormat},
                  {"version", kVersion},
                  {"scene", to_json(p.scene)},
                  {"cloud_height", p.cloud_height},
                  {"h0", p.h0},
                  {"deposition_steps", p.deposition_steps},
                  {"loading_steps", p.loading_steps},
                  {"deposited", state_json(p.deposited)},
                  {"loaded", state_json(p.loaded)}};
  return j.dump() + "\n";
}

Packing parse_packing(const std::string& text, const std::string& name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based: the byte after the last one read.
    throw InputError(place_of(text, e.byte > 0 ? e.byte - 1 : 0, name),
                     fmt::format("not a packing file (JSON syntax error: {})", e.what()));
  } catch (const json::out_of_range& e) {
    throw InputError(place_of_overflow(text, e.what(), name),
                     fmt::format("not a packing file (a number beyond the range of a double: {})", e.what()));
  }
  const Reader rd(name);
  const json& format = rd.member(j, "", "format");
  if (!format.is_string() || format.get<std::string>() != kFormat)
    rd.fail("format", fmt::format("not a packing file (\"format\" must be \"{}\")", kFormat));
  const json& version = rd.member(j, "", "version");
  if (!version.is_number_integer() || version.get<long>() != kVersion)
    rd.fail("version", fmt::format("packing file version {} is not supported (this swelldem reads version {})",
                                   version.dump(), kVersion));
  Packing p;
  p.source = name;
  p.scene = scene_from_json(rd.member(j, "", "scene"), name);
  validate_stored_scene(p.scene, name);
  p.cloud_height = rd.number(j, "", "cloud_height");
  p.h0 = rd.number(j, "", "h0");
  if (!(p.h0 > 0) || !(p.cloud_height > 0)) rd.fail("h0", "h0 and cloud_height must be > 0");
  p.deposition_steps = rd.count(j, "", "deposition_steps");
  p.loading_steps = rd.count(j, "", "loading_steps");
  p.deposited = rd.state(rd.member(j, "", "deposited"), "deposited", p.scene);
  p.loaded = rd.state(rd.member(j, "", "loaded"), "loaded", p.scene);
  if (!p.loaded.plate.active) rd.fail("loaded.plate.active", "the loaded state must have its plate on");
  return p;
}

Packing read_packing(const std::filesystem::path& path) {
  return parse_packing(io::read_input_file(path, "packing file"), path.string());
}

std::string packing_file_name(std::uint64_t seed) { return fmt::format("packing_{}.json", seed); }

}  // namespace swelldem::dem
