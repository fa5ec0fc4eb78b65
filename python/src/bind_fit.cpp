// python/src/bind_fit.cpp — swelldem.fit and swelldem.model1d: the fit of eq. 2 and the
// two-particle model, as `swelldem fit --json` and `swelldem model1d --json` give them.
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "core.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/lack_of_fit.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/model1d.hpp"
#include "swelldem/report/fit_report.hpp"
#include "swelldem/report/model1d_report.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::python {
namespace {

// The compression tests' options as `swelldem fit` takes them (window and diameter in µm).
fit::CompressionOptions compression_options(const py::dict& o) {
  const double window_um = option(o, "window_um", 25.0), diameter_um = option(o, "diameter_um", 0.0);
  if (!(window_um > 0.0 && std::isfinite(window_um)))
    throw InputError(fmt::format("--window-um: must be a finite number > 0, got {}", window_um));
  if (o.contains("diameter_um") && !(diameter_um > 0.0 && std::isfinite(diameter_um)))
    throw InputError(fmt::format("--diameter-um: must be a finite number > 0, got {}", diameter_um));
  fit::CompressionOptions c;
  c.window = window_um * 1e-6;
  apply_record_words(record_words(o), c);
  c.diameter = diameter_um * 1e-6;
  c.input = read_options(read_words(o, ""));
  return c;
}

// `swelldem fit --out`: fit.json, residuals.csv and (unless no_plot) fit.png, refused when the
// folder holds a manifest's test file (the file itself was checked before the fit).
void write_fit_folder(const std::string& out_path, const fit::CompressionData& data, const fit::FitResult& result,
                      bool plot) {
  const auto files = fit::input_files(data);
  const io::OutputClaim tests(out_path, io::TargetKind::folder,
                              std::vector<std::filesystem::path>(files.begin(), files.end()));
  io::OutputDir out(out_path);
  report::write_fit_outputs(out, data, result, plot);
  out.commit();
}

// The fit of a file (`text` empty) or of a CSV text in memory named `name`: the JSON that
// `swelldem fit --json` prints, and the lack-of-fit refusal's message ("" when none).
py::tuple fit(const std::string& path, const std::string& text, const py::dict& o) {
  const fit::CompressionOptions copt = compression_options(o);
  const fit::FitOptions fopt = fit_options(fit_words(o));
  const std::string out_path = option(o, "out", std::string());
  const bool plot = !option(o, "no_plot", false);
  if (!out_path.empty() && !text.empty()) throw InputError("out: writes the folder of a file's fit; give a path, not tests=");
  std::optional<io::OutputClaim> claim;  // refused before any work, as the command's
  if (!out_path.empty()) claim.emplace(out_path, io::TargetKind::folder, std::vector<std::filesystem::path>{path});
  LibraryCall call;
  auto [json, refusal] = call([&] {
    const fit::CompressionData data =
        text.empty() ? fit::read_compression_csv(path, copt) : fit::parse_compression_csv(text, path, copt);
    const fit::FitResult result = fit::fit_stiffness(data, fopt);
    if (!out_path.empty()) write_fit_folder(out_path, data, result, plot);
    std::string message;
    try {
      fit::refuse_lack_of_fit(data, result);
    } catch (const NumericalError& e) {
      message = e.what();
    }
    return std::pair{report::to_json(result), message};
  });
  return py::make_tuple(to_python(json), refusal);
}

// `swelldem model1d --json` and its curve (--out's columns) as arrays.
py::dict model1d(const py::dict& o) {
  Model1dParams q;
  q.K0 = option(o, "K0", q.K0);
  q.beta_K = option(o, "beta", q.beta_K);
  q.gamma_K = option(o, "gamma", q.gamma_K);
  q.alpha_r = option(o, "alpha_r", q.alpha_r);
  const double x_max = option(o, "x_max", 0.5);
  const int points = option(o, "points", 201);
  if (!(q.K0 > 0 && std::isfinite(q.K0))) throw InputError("--K0: must be a finite number > 0");
  if (!(q.beta_K > 0 && q.beta_K <= 1)) throw InputError("--beta: must be in (0, 1]");
  if (!(q.gamma_K >= 0 && std::isfinite(q.gamma_K))) throw InputError("--gamma: must be a finite number >= 0");
  if (!(q.alpha_r >= 0 && std::isfinite(q.alpha_r))) throw InputError("--alpha-r: must be a finite number >= 0");
  if (!(x_max > 0 && std::isfinite(x_max))) throw InputError("--x-max: must be a finite number > 0");
  if (points < 2 || points > 10000000) throw InputError("--points: must be in [2, 10000000]");
  const auto p = optional_option<double>(o, "p");
  if (p && !(*p >= 0 && std::isfinite(*p))) throw InputError("--p: must be a finite number >= 0");
  q.p = p ? *p : Model1d::p_hat(q.K0, q.beta_K, q.gamma_K, q.alpha_r) / 10.0;
  const Model1d model(q);
  const Model1dSummary s = model.analyse(x_max);
  std::vector<double> x, eps_n, eps_swelling, eps_softening, deps_dx;
  for (const auto& point : model.curve(x_max, points)) {
    x.push_back(point.x);
    eps_n.push_back(point.eps_n);
    eps_swelling.push_back(point.eps_swelling);
    eps_softening.push_back(point.eps_softening);
    deps_dx.push_back(point.deps_dx);
  }
  py::dict curve;
  curve["x"] = to_array(x);
  curve["eps_n"] = to_array(eps_n);
  curve["eps_swelling"] = to_array(eps_swelling);
  curve["eps_softening"] = to_array(eps_softening);
  curve["deps_dx"] = to_array(deps_dx);
  py::dict out;
  out["summary"] = to_python(report::to_json(q, s, x_max));
  out["curve"] = curve;
  return out;
}

}  // namespace

FitWords fit_words(const py::dict& o) {
  FitWords w;
  w.mode = option(o, "mode", w.mode);
  w.weights = option(o, "weights", w.weights);
  w.loss = option(o, "loss", w.loss);
  w.loss_scale = option(o, "loss_scale", w.loss_scale);
  w.beta_given = o.contains("beta");
  w.beta = option(o, "beta", w.beta);
  w.fix = option(o, "fix", w.fix);
  w.free = option(o, "free", w.free);
  w.brittle = option(o, "brittle", w.brittle);
  w.starts = option(o, "starts", w.starts);
  w.max_iterations = option(o, "max_iterations", w.max_iterations);
  w.min_r2 = option(o, "min_r2", w.min_r2);
  w.flag_z = option(o, "flag_z", w.flag_z);
  w.lack_of_fit_level = option(o, "lack_of_fit_level", w.lack_of_fit_level);
  w.accept_lack_of_fit = option(o, "accept_lack_of_fit", w.accept_lack_of_fit);
  return w;
}

RecordWords record_words(const py::dict& o) {
  RecordWords w;
  w.contact = option(o, "contact", w.contact);
  w.contact_sd = option(o, "contact_sd", w.contact_sd);
  const long baseline = option(o, "baseline_readings", static_cast<long>(w.baseline_readings));
  if (baseline < 2 || baseline > 100000)
    throw InputError("--baseline-readings: must be in [2, 100000], got " + std::to_string(baseline));
  w.baseline_readings = static_cast<std::size_t>(baseline);
  w.at_break = option(o, "at_break", w.at_break);
  w.cyclic = option(o, "cyclic", w.cyclic);
  w.cycle_tolerance = option(o, "cycle_tolerance", w.cycle_tolerance);
  return w;
}

ReadWords read_words(const py::dict& o, const std::string& prefix) {
  auto key = [&](const char* name) { return prefix + name; };
  return ReadWords{option(o, key("column").c_str(), std::vector<std::string>{}),
                   option(o, key("header_row").c_str(), 0L), option(o, key("delimiter").c_str(), std::string()),
                   option(o, key("decimal").c_str(), std::string())};
}

void bind_fit(py::module_& m) {
  m.def("fit", &fit, py::arg("path"), py::arg("text"), py::arg("options"));
  m.def("model1d", &model1d, py::arg("options"));
}

}  // namespace swelldem::python
