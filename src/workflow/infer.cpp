// The inverse calibration workflow (workflow/infer.hpp).
#include "swelldem/workflow/infer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "swelldem/distribute/parallel.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/clock.hpp"
#include "swelldem/infer/compression_likelihood.hpp"
#include "swelldem/io/output.hpp"

namespace swelldem {
namespace {

// The scene file and overrides, the quasi-static driver's settings where no --set gave the key.
dem::Scene infer_scene(const InferOptions& o) {
  dem::SceneSources sources;
  dem::Scene scene = dem::load_scene(o.scene, o.overrides, &sources);
  auto unset = [&](const std::string& key) {
    const auto it = sources.find(key);
    return it == sources.end() || it->second.origin != dem::KeyOrigin::set_option;
  };
  if (unset("driver")) scene.driver = dem::Driver::quasi_static;
  if (scene.driver == dem::Driver::quasi_static) {
    if (unset("qs_tolerance")) scene.qs_tolerance = 1e-2;
    if (unset("curve_points")) scene.curve_points = 25;
  }
  for (double f : o.forces) {
    dem::Scene at = scene;
    at.force = f;
    dem::validate(at, sources);
  }
  dem::validate(scene, sources);
  scene.deposition_stiffness = dem::deposition_stiffness(scene);  // one deposit per packing, whatever k0
  return scene;
}

void check_pairs(const InferOptions& o) {
  if (o.measured.empty()) throw InputError(Location{"--measured", 0, 0, ""}, "no measured curve: give --measured FILE --force F");
  if (o.measured.size() != o.forces.size())
    throw InputError(Location{"--force", 0, 0, ""},
                     fmt::format("{} --measured file(s) but {} --force value(s): give one --force (N) per --measured "
                                 "curve, in pairs",
                                 o.measured.size(), o.forces.size()));
}

double last_time(const std::vector<MeasuredCurve>& curves) {
  double t = 0;
  for (const auto& c : curves)
    if (c.has_time) t = std::max(t, c.time.back());
  return t;
}

// The prior of the particles' friction when inferred: uniform over the Coulomb coefficients of
// dry grains and seeds.
constexpr double kMuLo = 0.1, kMuHi = 1.0;

// The free parameters with their priors, the fixed ones at the fit's values (or --tau-h).
infer::ParameterSet parameter_set(const InferOptions& o, const fit::FitResult& fit, const std::vector<MeasuredCurve>& curves,
                                  double mu, std::vector<std::string>& notes) {
  const std::vector<std::string> names = infer::parse_parameter_list(o.params, "--params");
  infer::ParameterSet p;
  p.mu = mu;
  p.k0 = fit.k0();
  p.beta_k = fit.beta_k();
  p.gamma_k = fit.gamma_k();
  const bool has_time = std::any_of(curves.begin(), curves.end(), [](const auto& c) { return c.has_time; });
  const double t_end = last_time(curves);
  p.tau = o.tau ? *o.tau : has_time ? t_end / 4.0 : 0.0;
  const bool tau_named = std::find(names.begin(), names.end(), "tau") != names.end();
  if (has_time && !tau_named && !o.tau)
    throw InputError(Location{"--params", 0, 0, ""}, "the measured curve has a time axis: infer tau (--params ...,tau) or fix it with --tau-h");
  if (tau_named && o.tau) notes.push_back("tau fixed by --tau-h, not inferred");
  if (tau_named && !has_time) notes.push_back("tau not inferred: every measured curve is on an x axis");
  for (const auto& n : names) {
    if (n == "k0") p.free.push_back(infer::make_prior("k0", infer::Scale::log_uniform, fit.k0() / 10, fit.k0() * 10));
    if (n == "beta_k") p.free.push_back(infer::make_prior("beta_k", infer::Scale::log_uniform, 1e-3, 1.0));
    if (n == "gamma_k") p.free.push_back(infer::make_prior("gamma_k", infer::Scale::uniform, 0.0, 60.0));
    if (n == "tau" && has_time && !o.tau)
      p.free.push_back(infer::make_prior("tau", infer::Scale::log_uniform, t_end / 50, 2 * t_end));
    if (n == "mu") p.free.push_back(infer::make_prior("mu", infer::Scale::uniform, kMuLo, kMuHi));
  }
  return p;
}

// m packings from seeds scene.seed + j, each deposited and loaded once.
std::vector<dem::Packing> prepare_packings(const dem::Scene& scene, int m, int threads, const dem::Progress& run_progress) {
  std::vector<std::optional<dem::Packing>> made(static_cast<std::size_t>(m));
  parallel_for(static_cast<std::size_t>(m), threads, [&](std::size_t j) {
    dem::Scene s = scene;
    s.seed = scene.seed + j;
    made[j] = dem::prepare(s, run_progress);
  });
  std::vector<dem::Packing> out;
  for (auto& p : made) out.push_back(std::move(*p));
  return out;
}

}  // namespace

InferOptions default_infer_options(const std::string& data_dir) {
  InferOptions o;
  o.compression = data_dir + "/compression/synthetic_couscous.csv";
  o.scene = data_dir + "/scenes/oedometer.toml";
  return o;
}

DemForwardModel::DemForwardModel(dem::Scene scene, const std::vector<dem::Packing>* packings, int threads,
                                 distribute::Done progress, std::size_t curve, dem::Progress run_progress)
    : scene_(std::move(scene)),
      packings_(packings),
      threads_(threads),
      progress_(std::move(progress)),
      curve_(curve),
      run_progress_(std::move(run_progress)) {
  const double x_end = scene_.x_end_fraction * scene_.x_max;
  for (int k = 0; k <= scene_.curve_points; ++k) grid_.push_back(x_end * k / scene_.curve_points);
}

dem::Scene DemForwardModel::scene_of(const infer::ForwardRun& run) const {
  dem::Scene s = dem::with_softening(scene_, run.law);
  if (run.mu) s.mu = *run.mu;  // the particles' friction; the walls' (mu_wall) stays the scene's
  return s;
}

namespace {

// A run as it crosses between ranks in a call's inputs: [k0, beta_k, gamma_k, packing(, mu)], mu when
// inferred (MessagePack keeps every double's bits). Every field of infer::ForwardRun is carried here,
// and only here.
nlohmann::json run_to_json(const infer::ForwardRun& r) {
  nlohmann::json j = {r.law.k0, r.law.beta_k, r.law.gamma_k, r.packing};
  if (r.mu) j.push_back(*r.mu);
  return j;
}

infer::ForwardRun run_from_json(const nlohmann::json& j) {
  return {SofteningLaw(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()), j.at(3).get<int>(),
          j.size() > 4 ? std::optional<double>(j.at(4).get<double>()) : std::nullopt};
}

}  // namespace

// A call's inputs, sent to every rank: {"curve": c, "runs": [run_to_json(run), ...]}.
std::size_t DemForwardModel::curve_of(const std::string& inputs) {
  return distribute::from_bytes(inputs).at("curve").get<std::size_t>();
}

distribute::Task DemForwardModel::members(const std::string& inputs) const {
  const nlohmann::json j = distribute::from_bytes(inputs);
  std::vector<infer::ForwardRun> runs;
  for (const auto& r : j.at("runs")) runs.push_back(run_from_json(r));
  return [this, runs](std::size_t i) {
    const auto& run = runs[i];
    const dem::Packing& packing = (*packings_)[static_cast<std::size_t>(run.packing)];
    dem::Scene s = scene_of(run);
    s.seed = packing.scene.seed;
    dem::RunOptions options;
    options.progress = run_progress_;
    const dem::RunResult r = dem::swell(packing, s, options);
    if (!r.complete) return distribute::to_bytes(nullptr);
    const PredictedCurve c = predicted_curve_of(r.curve);
    nlohmann::json values = nlohmann::json::array();
    for (double x : grid_) values.push_back(interpolate(c, std::min(x, c.x.back())).value_or(c.dh_h0.back()));
    return distribute::to_bytes(values);
  };
}

std::vector<std::optional<Eigen::VectorXd>> DemForwardModel::curves(const std::vector<infer::ForwardRun>& runs) {
  nlohmann::json inputs = {{"curve", curve_}, {"runs", nlohmann::json::array()}};
  for (const auto& r : runs) inputs["runs"].push_back(run_to_json(r));
  const auto bytes = distribute::run_members(
      runs.size(), threads_, distribute::to_bytes(inputs), [this](const std::string& in) { return members(in); }, progress_);
  std::vector<std::optional<Eigen::VectorXd>> out;
  for (const auto& b : bytes) {
    const nlohmann::json j = distribute::from_bytes(b);
    if (j.is_null()) {
      out.emplace_back();
      continue;
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t k = 0; k < j.size(); ++k) v[static_cast<Eigen::Index>(k)] = j[k].get<double>();
    out.emplace_back(std::move(v));
  }
  return out;
}

InferResult infer_posterior(const InferOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  InferResult r;
  r.date = io::utc_now();
  r.ranks = distribute::ranks();
  r.threads = o.threads;
  r.noise_sd = o.noise_sd;
  r.budget = o.budget;
  r.seed = o.seed;
  r.overrides = o.overrides;
  r.forces = o.forces;
  check_pairs(o);
  const dem::Scene scene = infer_scene(o);
  const fit::CompressionData data = fit::read_compression_csv(o.compression, o.compression_options);
  r.compression = {o.compression, data.sha256};
  r.scene_file = {o.scene, io::sha256_file(o.scene)};
  for (const auto& m : o.measured) {
    r.curves.push_back(read_measured_curve(m, o.measured_input, o.measured_logger));
    r.measured.push_back({m, io::sha256_file(m)});
  }
  r.fit = fit::fit_stiffness(data, o.fit);
  const infer::CompressionLikelihood compression = infer::compression_likelihood(data);
  const infer::ParameterSet parameters = parameter_set(o, r.fit, r.curves, scene.mu, r.notes);
  infer::InferenceOptions io;
  io.budget = o.budget;
  io.members = o.members;
  io.box_widen = o.box_widen;
  io.noise_sd = o.noise_sd;
  io.sampler.seed = o.seed;
  io.sampler.samples = o.samples;
  io.sampler.burn_in = 5000;
  io.stage = o.stage;
  int stiffness_free = 0;
  for (const auto& p : parameters.free) stiffness_free += p.name != "tau" ? 1 : 0;
  infer::check_budget(stiffness_free, static_cast<int>(o.measured.size()), io);  // before any DEM run
  if (o.stage) o.stage(fmt::format("preparing {} packings", o.members));
  const std::vector<dem::Packing> packings = prepare_packings(scene, o.members, o.threads, o.run_progress);
  std::vector<DemForwardModel> models;
  models.reserve(o.measured.size());
  std::vector<infer::CurveInput> curves;
  for (std::size_t c = 0; c < o.measured.size(); ++c) {
    dem::Scene at = scene;
    at.force = o.forces[c];
    models.emplace_back(at, &packings, o.threads, o.progress, c, o.run_progress);
    curves.push_back({r.curves[c], &models.back(), scene.x_max, fmt::format("F = {:g} N", o.forces[c])});
  }
  if (!distribute::is_root())  // the other ranks of an MPI job run the DEM members of every round, nothing else
    distribute::serve_calls(o.threads, [&](const std::string& in) { return models.at(DemForwardModel::curve_of(in)).members(in); });
  r.inference = infer::run_inference(parameters, compression, curves, io);
  distribute::end_calls();
  r.scene = scene;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace swelldem
