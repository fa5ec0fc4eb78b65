// python/src/bind_workflows.cpp — swelldem.prepare and swelldem.calibrate: the workflows behind
// `swelldem prepare` and `swelldem calibrate`, their summaries as the commands write them
// (prepare.json, calibrate.json) and their curves as arrays.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "core.hpp"
#include "swelldem/dem/drivers.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/distribute/parallel.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/calibrate_report.hpp"
#include "swelldem/report/prepare_report.hpp"
#include "swelldem/workflow/calibrate.hpp"
#include "swelldem/workflow/option_words.hpp"
#include "swelldem/workflow/prepare.hpp"

namespace swelldem::python {
namespace {

int threads_option(const py::dict& o) {
  const int threads = option(o, "threads", default_threads());
  if (threads < 1 || threads > 1024) throw InputError("--threads: must be in [1, 1024], got " + std::to_string(threads));
  return threads;
}

py::object progress_option(const py::dict& o) { return o.contains("progress") ? py::object(o["progress"]) : py::none(); }

// `count` packings of the scene: {"summary": prepare.json, "packings": [{seed, file, h0, text, ...}]};
// with `out`, the folder `swelldem prepare --out` writes.
py::dict prepare(const py::dict& o) {
  const std::string config = o["config"].cast<std::string>();
  const auto overrides = option(o, "set", std::vector<std::string>{});
  const int count = option(o, "count", 1);
  if (count < 1 || count > 100000) throw InputError("--count: must be in [1, 100000], got " + std::to_string(count));
  const int threads = threads_option(o);
  const std::string out_path = option(o, "out", std::string());
  const py::object progress = progress_option(o);
  LibraryCall call;
  auto [summary, packings] = call([&] {
    dem::SceneSources sources;
    const dem::Scene scene = dem::load_scene(config, overrides, &sources);
    dem::validate(scene, sources);
    std::optional<io::OutputDir> out;
    if (!out_path.empty()) out.emplace(out_path, std::vector<std::filesystem::path>{config});
    auto done = [&](std::size_t n, std::size_t total) { call.report(progress, n, total); };
    auto stop_point = [&](const dem::Oedometer&, double) { call.checkpoint(); };
    auto packings = prepare_packings(scene, static_cast<std::size_t>(count), threads, done, stop_point);
    const nlohmann::json summary = report::prepare_json(scene, packings, 1, threads);
    if (out) {
      report::write_prepared(*out, packings, summary);
      out->commit();
    }
    return std::pair{summary, std::move(packings)};
  });
  py::list list;
  for (const auto& p : packings) {
    py::dict d;
    d["seed"] = p.seed, d["file"] = p.file, d["text"] = p.text, d["h0"] = p.h0;
    d["complete"] = p.complete(), d["stop_message"] = p.stop_message;
    d["deposition_steps"] = p.deposition_steps, d["loading_steps"] = p.loading_steps;
    list.append(d);
  }
  py::dict result;
  result["summary"] = to_python(summary);
  result["packings"] = list;
  return result;
}

// The library's options from the Python layer's (the command line's names, defaults and units).
CalibrateOptions calibrate_options(const py::dict& o) {
  CalibrateOptions c = default_calibrate_options(o["data_dir"].cast<std::string>());
  c.compression = option(o, "compression", c.compression);
  c.measured = option(o, "measured", c.measured);
  c.scene = option(o, "config", c.scene);
  c.overrides = option(o, "set", c.overrides);
  c.force = optional_option<double>(o, "force");
  c.stress_kpa = optional_option<double>(o, "stress_kpa");
  if (const auto tau_h = optional_option<double>(o, "tau_h")) c.tau = *tau_h * 3600.0;
  c.compression_options.window = option(o, "window_um", 25.0) * 1e-6;
  apply_record_words(record_words(o), c.compression_options);
  c.compression_options.input = read_options(read_words(o, ""));
  c.measured_input = read_options(read_words(o, "measured_"));
  c.measured_logger = logger_options(o);
  c.fit = fit_options(fit_words(o));
  c.members = option(o, "members", c.members);
  if (c.members < 1 || c.members > 100000) throw InputError("--members: must be in [1, 100000]");
  c.driver = dem::driver_from_name(option(o, "driver", std::string("quasi_static")));
  c.draw_seed = option(o, "seed", c.draw_seed);
  c.noise_sd = option(o, "noise_sd", c.noise_sd);
  c.packings = option(o, "packings", std::string());
  c.threads = threads_option(o);
  c.plots = !option(o, "no_plot", false);
  c.out = option(o, "out", std::string());
  return c;
}

py::dict band_arrays(const PredictiveBand& b) {
  py::dict d;
  d["x"] = to_array(b.x), d["mean"] = to_array(b.mean), d["sd"] = to_array(b.sd);
  d["lo"] = to_array(b.lo), d["hi"] = to_array(b.hi);
  return d;
}

py::list member_curves(const EnsemblePrediction& p) {
  py::list members;
  for (const auto& m : p.members) {
    std::vector<double> x, dh_h0;
    for (const auto& point : m.run.curve) x.push_back(point.x), dh_h0.push_back(point.dh_h0);
    py::dict d;
    d["index"] = m.index, d["packing_seed"] = m.packing_seed, d["complete"] = m.complete();
    d["k0"] = m.parameters.k0, d["beta_k"] = m.parameters.beta_k, d["gamma_k"] = m.parameters.gamma_k;
    d["x"] = to_array(x), d["dh_h0"] = to_array(dh_h0);
    members.append(d);
  }
  return members;
}

// {"summary": calibrate.json, "band": band.csv's main columns, "members": each member's curve};
// with `out`, the folder `swelldem calibrate --out` writes, and "files".
py::dict calibrate(const py::dict& o) {
  CalibrateOptions options = calibrate_options(o);
  const py::object progress = progress_option(o);
  LibraryCall call;
  options.progress = [&](std::size_t n, std::size_t total) { call.report(progress, n, total); };
  options.run_progress = [&](const dem::Oedometer&, double) { call.checkpoint(); };
  auto [r, files] = call([&] {
    CalibrationResult r;
    std::vector<std::string> files;
    if (options.out.empty())
      r = swelldem::calibrate(options);
    else
      files = report::calibrate_and_write(options, r);
    return std::pair{std::move(r), files};
  });
  py::dict out;
  out["summary"] = to_python(report::calibration_json(r));
  out["band"] = band_arrays(r.prediction.band);
  out["members"] = member_curves(r.prediction);
  if (!options.out.empty()) out["files"] = files;
  return out;
}

}  // namespace

void bind_workflows(py::module_& m) {
  m.def("prepare", &prepare, py::arg("options"));
  m.def("calibrate", &calibrate, py::arg("options"));
}

}  // namespace swelldem::python
