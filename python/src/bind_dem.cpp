// python/src/bind_dem.cpp — swelldem.Scene and swelldem.simulate: a scene as the command line
// reads and validates it, and one DEM oedometer run as `swelldem simulate` makes it, with the
// particles' snapshots that `simulate --vtk-every` writes as VTK frames (as arrays).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "core.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/report/run_report.hpp"
#include "swelldem/workflow/simulation_scene.hpp"

namespace swelldem::python {
namespace {

// The scene file with the overrides, validated: its keys (summary.json's "scene", with
// `dimension` also for the 2D layer, whose files leave it out as they did before the 3D cell)
// and its TOML.
py::tuple load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  dem::SceneSources sources;
  const dem::Scene scene = dem::load_scene(path, overrides, &sources);
  dem::validate(scene, sources);
  nlohmann::json keys = dem::to_json(scene);
  keys["dimension"] = scene.dimension;
  return py::make_tuple(to_python(keys), dem::to_toml(scene));
}

// curve.csv's columns, each as an array (step as integers).
py::dict curve_arrays(const dem::RunResult& r) {
  const std::size_t n = r.curve.size();
  py::array_t<long long> step(static_cast<py::ssize_t>(n));
  std::vector<double> t(n), x(n), h(n), dh_h0(n), ke(n), unbalanced(n), overlap(n), coordination(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = r.curve[i];
    step.mutable_data()[i] = p.step;
    t[i] = p.t, x[i] = p.x, h[i] = p.h, dh_h0[i] = p.dh_h0, ke[i] = p.kinetic_energy;
    unbalanced[i] = p.unbalanced_force, overlap[i] = p.max_overlap_ratio, coordination[i] = p.coordination;
  }
  py::dict c;
  c["step"] = step;
  c["t"] = to_array(t);
  c["x"] = to_array(x);
  c["h"] = to_array(h);
  c["dh_h0"] = to_array(dh_h0);
  c["kinetic_energy"] = to_array(ke);
  c["unbalanced_force"] = to_array(unbalanced);
  c["max_overlap_ratio"] = to_array(overlap);
  c["coordination"] = to_array(coordination);
  return c;
}

// One snapshot of the engine, copied off it during the run (numpy arrays are made after, with the
// GIL): the swelling step, x, the plate's height and the particles' arrays under the engine's
// names (dem::Particles), the 3D cell's z, vz, fz, omega_x, omega_y only in 3D.
struct Snapshot {
  long step = 0;
  double x = 0, plate_height = 0;
  std::vector<std::pair<const char*, std::vector<double>>> particles;
};

Snapshot take_snapshot(const dem::Engine& e, long step, double x) {
  const dem::Particles& p = e.particles();
  const bool three_d = p.dimension == 3;
  Snapshot s{step, x, e.plate().y, {}};
  auto add = [&s](const char* name, const std::vector<double>& v) { s.particles.emplace_back(name, v); };
  add("x", p.x), add("y", p.y);
  if (three_d) add("z", p.z);
  add("vx", p.vx), add("vy", p.vy);
  if (three_d) add("vz", p.vz);
  add("fx", p.fx), add("fy", p.fy);
  if (three_d) add("fz", p.fz);
  add("r", p.r), add("k", p.k);
  if (three_d) add("omega_x", p.omega_x), add("omega_y", p.omega_y);
  add("omega", p.omega);
  return s;
}

py::list snapshot_list(const std::vector<Snapshot>& snapshots) {
  py::list list;
  for (const Snapshot& s : snapshots) {
    py::dict particles;
    for (const auto& [name, v] : s.particles) particles[name] = to_array(v);
    py::dict d;
    d["step"] = s.step, d["x"] = s.x, d["plate_height"] = s.plate_height, d["particles"] = particles;
    list.append(d);
  }
  return list;
}

// One run: {"curve": curve.csv's columns, "summary": summary.json, "scene": the scene's TOML,
// "snapshots": one dict per snapshot when snapshot_every > 0}.
py::dict simulate(const py::dict& o) {
  SimulationSceneRequest request;
  request.config = o["config"].cast<std::string>();
  request.config_given = option(o, "config_given", true);
  request.overrides = option(o, "set", std::vector<std::string>{});
  request.force = optional_option<double>(o, "force");
  request.force_option = "force";
  const std::string packing_path = option(o, "packing", std::string());
  const int threads = option(o, "threads", 0);
  if (threads < 0 || threads > 1024) throw InputError("--threads: must be in [0, 1024]");
  const long snapshot_every = option(o, "snapshot_every", 0L);
  if (snapshot_every < 0) throw InputError("snapshot_every: must be >= 0 (swelling steps between two snapshots)");
  std::vector<Snapshot> snapshots;
  const py::object progress = o.contains("progress") ? py::object(o["progress"]) : py::none();
  LibraryCall call;
  auto [scene, result] = call([&] {
    std::optional<dem::Packing> packing;
    if (!packing_path.empty()) packing = dem::read_packing(packing_path);
    const dem::Scene scene = simulation_scene(request, packing);
    dem::RunOptions run;
    run.threads = threads;
    run.progress = [&](const dem::Oedometer& oed, double fraction) {
      call.report(progress, std::string(dem::to_string(oed.phase)), fraction);
    };
    run.snapshot_every = snapshot_every;
    run.snapshot = [&snapshots](const dem::Engine& e, long step, double x) { snapshots.push_back(take_snapshot(e, step, x)); };
    dem::RunResult r = packing ? dem::swell(*packing, scene, run) : dem::run_oedometer(scene, run);
    return std::pair{scene, std::move(r)};
  });
  py::dict out;
  out["curve"] = curve_arrays(result);
  out["summary"] = to_python(report::summary_json(scene, result));
  out["scene"] = dem::to_toml(scene);
  if (snapshot_every > 0) out["snapshots"] = snapshot_list(snapshots);
  return out;
}

}  // namespace

void bind_dem(py::module_& m) {
  m.def("load_scene", &load_scene, py::arg("path"), py::arg("overrides"));
  m.def("simulate", &simulate, py::arg("options"));
}

}  // namespace swelldem::python
