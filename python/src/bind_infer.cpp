// python/src/bind_infer.cpp — swelldem.infer: the inverse calibration behind `swelldem infer`, its
// summary as the command writes it (infer.json) and its posterior samples and predictive bands as
// arrays.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "core.hpp"
#include "swelldem/infer/summary.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/infer_report.hpp"
#include "swelldem/workflow/infer.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::python {
namespace {

void check_positive(double v, const char* option) {
  if (!(v > 0.0 && std::isfinite(v))) throw InputError(fmt::format("{}: must be a finite number > 0, got {}", option, v));
}

void check_non_negative(double v, const char* option) {
  if (!(v >= 0.0 && std::isfinite(v))) throw InputError(fmt::format("{}: must be a finite number >= 0, got {}", option, v));
}

}  // namespace

LoggerOptions logger_options(const py::dict& o) {
  const double t0_h = option(o, "t0_h", 0.0);
  check_non_negative(t0_h, "--t0-h");
  const auto h0_mm = optional_option<double>(o, "h0_mm");
  if (h0_mm) check_positive(*h0_mm, "--h0-mm");
  LoggerOptions logger;
  logger.t0 = t0_h * 3600.0;
  logger.h0 = h0_mm ? *h0_mm * 1e-3 : 0.0;
  logger.t0_stamp = option(o, "t0_at", std::string());
  return logger;
}

namespace {

// The measured curves, their forces and the logger's t0 and h0 (hours and mm, as the command's).
void measured_options(const py::dict& o, InferOptions& c) {
  c.measured = option(o, "measured", c.measured);
  c.forces = option(o, "force", c.forces);
  for (double f : c.forces) check_positive(f, "--force");
  c.measured_logger = logger_options(o);
  c.measured_input = read_options(read_words(o, "measured_"));
}

// The library's options from the Python layer's (the command line's names, defaults and units).
InferOptions infer_options(const py::dict& o) {
  InferOptions c = default_infer_options(o["data_dir"].cast<std::string>());
  c.compression = option(o, "compression", c.compression);
  c.scene = option(o, "config", c.scene);
  c.overrides = option(o, "set", c.overrides);
  measured_options(o, c);
  const double window_um = option(o, "window_um", 25.0);
  check_positive(window_um, "--window-um");
  c.compression_options.window = window_um * 1e-6;
  c.compression_options.input = read_options(read_words(o, ""));
  c.fit = fit_options(fit_words(o));
  c.params = option(o, "params", c.params);
  if (const auto tau_h = optional_option<double>(o, "tau_h")) {
    check_positive(*tau_h, "--tau-h");
    c.tau = *tau_h * 3600.0;
  }
  c.noise_sd = option(o, "noise_sd", c.noise_sd);
  check_non_negative(c.noise_sd, "--noise-sd");
  c.budget = option(o, "budget", c.budget);
  if (c.budget < 1 || c.budget > 1000000)
    throw InputError(fmt::format("--budget: must be in [1, 1000000], got {}", c.budget));
  c.members = option(o, "members", c.members);
  if (c.members < 2 || c.members > 1000) throw InputError(fmt::format("--members: must be in [2, 1000], got {}", c.members));
  c.box_widen = option(o, "box_widen", c.box_widen);
  if (!(c.box_widen >= 0.0 && c.box_widen <= 100.0))
    throw InputError(fmt::format("--box-widen: must be in [0, 100], got {}", c.box_widen));
  c.seed = option(o, "seed", c.seed);
  c.threads = option(o, "threads", default_threads());
  if (c.threads < 1 || c.threads > 1024) throw InputError(fmt::format("--threads: must be in [1, 1024], got {}", c.threads));
  c.out = option(o, "out", std::string());
  return c;
}

// posterior.csv's columns (chain, then the values in SI and the log posterior), full precision.
py::dict sample_arrays(const infer::PosteriorSamples& s, const infer::ParameterSet& p) {
  const auto n = static_cast<std::size_t>(s.z.rows());
  const Eigen::Index per_chain = s.z.rows() / std::max(1, s.chains);
  py::array_t<long long> chain(static_cast<py::ssize_t>(n));
  std::vector<double> k0(n), beta_k(n), gamma_k(n), tau(n), mu(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    const infer::ParameterValues v = p.values(s.z.row(row).transpose());
    chain.mutable_data()[k] = row / per_chain;
    k0[k] = v[0], beta_k[k] = v[1], gamma_k[k] = v[2], tau[k] = v[3], mu[k] = v[4];
  }
  py::dict d;
  d["chain"] = chain;
  d["k0"] = to_array(k0), d["beta_k"] = to_array(beta_k), d["gamma_k"] = to_array(gamma_k), d["tau"] = to_array(tau);
  d["mu"] = to_array(mu);
  d["log_posterior"] = to_array(s.log_density);
  return d;
}

// predictive.csv's bands, one dict per measured curve.
py::list predictive_bands(const InferResult& r) {
  py::list bands;
  for (std::size_t c = 0; c < r.inference.curves.size(); ++c) {
    const auto b = infer::predictive_band(r.inference, c, r.noise_sd);
    py::dict d;
    d["force"] = r.forces[c];
    d["x"] = to_array(b.x), d["mean"] = to_array(b.mean), d["lo"] = to_array(b.lo), d["hi"] = to_array(b.hi);
    d["sd"] = to_array(b.sd);
    bands.append(d);
  }
  return bands;
}

// {"summary": infer.json, "samples": the joint posterior's, "compression_samples": the compression
// tests' alone (None without them), "predictive": the bands}; with `out`, the folder `swelldem
// infer --out` writes, and "files".
py::dict infer(const py::dict& o) {
  InferOptions options = infer_options(o);
  const bool plots = !option(o, "no_plot", false);
  const py::object progress = o.contains("progress") ? py::object(o["progress"]) : py::none();
  LibraryCall call;
  options.progress = [&](std::size_t n, std::size_t total) { call.report(progress, n, total); };
  options.run_progress = [&](const dem::Oedometer&, double) { call.checkpoint(); };
  options.stage = [&](const std::string&) { call.checkpoint(); };
  auto [r, files] = call([&] {
    InferResult r;
    std::vector<std::string> files;
    if (options.out.empty()) {
      r = infer_posterior(options);
      return std::pair{std::move(r), files};
    }
    std::vector<std::filesystem::path> inputs = {options.compression, options.scene};
    for (const auto& m : options.measured) inputs.emplace_back(m);
    const io::OutputClaim claim(options.out, io::TargetKind::folder, inputs);  // refused before the DEM
    files = report::infer_and_write(options, plots, r);
    return std::pair{std::move(r), files};
  });
  py::dict out;
  out["summary"] = to_python(report::inference_json(r));
  out["samples"] = sample_arrays(r.inference.joint, r.inference.parameters);
  out["compression_samples"] = r.inference.compression_only
                                   ? py::object(sample_arrays(*r.inference.compression_only, r.inference.parameters))
                                   : py::none();
  out["predictive"] = predictive_bands(r);
  if (!options.out.empty()) out["files"] = files;
  return out;
}

}  // namespace

void bind_infer(py::module_& m) { m.def("infer", &infer, py::arg("options")); }

}  // namespace swelldem::python
