// python/src/bind_dem.cpp — swelldem.Scene and swelldem.simulate: a scene as the command line
// reads and validates it, and one DEM oedometer run as `swelldem simulate` makes it.
#include <optional>
#include <string>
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

// The scene file with the overrides, validated: its keys (summary.json's "scene") and its TOML.
py::tuple load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  dem::SceneSources sources;
  const dem::Scene scene = dem::load_scene(path, overrides, &sources);
  dem::validate(scene, sources);
  return py::make_tuple(to_python(dem::to_json(scene)), dem::to_toml(scene));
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

// One run: {"curve": curve.csv's columns, "summary": summary.json, "scene": the scene's TOML}.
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
    dem::RunResult r = packing ? dem::swell(*packing, scene, run) : dem::run_oedometer(scene, run);
    return std::pair{scene, std::move(r)};
  });
  py::dict out;
  out["curve"] = curve_arrays(result);
  out["summary"] = to_python(report::summary_json(scene, result));
  out["scene"] = dem::to_toml(scene);
  return out;
}

}  // namespace

void bind_dem(py::module_& m) {
  m.def("load_scene", &load_scene, py::arg("path"), py::arg("overrides"));
  m.def("simulate", &simulate, py::arg("options"));
}

}  // namespace swelldem::python
