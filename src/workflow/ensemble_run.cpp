// The ensemble prediction (workflow/ensemble_run.hpp): members in parallel, then the band statistics.
#include "swelldem/workflow/ensemble_run.hpp"

#include <cmath>

#include <fmt/format.h>

#include "swelldem/dem/guards.hpp"
#include "swelldem/dem/run_result_json.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"

namespace swelldem {
namespace {

// One member: its packing (prepared, or the stored one), swelled with its own parameters and, when
// asked, with the fitted ones. A guard stop in the preparation stops both.
void run_member(EnsembleMember& m, const dem::Scene& base, const SofteningLaw& fitted, const EnsembleOptions& o) {
  dem::Scene at_fit = dem::with_softening(base, fitted);
  at_fit.seed = m.packing_seed;
  const dem::Scene own = dem::with_softening(at_fit, m.parameters);
  std::optional<dem::Packing> packing;
  try {
    packing = o.packings ? dem::packing_for((*o.packings)[static_cast<std::size_t>(m.index)], at_fit, o.run_progress)
                         : dem::prepare(at_fit, o.run_progress);
  } catch (const dem::GuardStop& stop) {
    m.run.stop_message = stop.what();
    if (o.split_sources) m.at_fit = m.run;
    return;
  }
  dem::RunOptions run;
  run.progress = o.run_progress;
  m.run = dem::swell(*packing, own, run);
  if (o.split_sources) m.at_fit = dem::swell(*packing, at_fit, run);
}

// The fitted parameters and the draws as rank 0 has them, on every rank: member i runs with the
// same inputs whichever rank runs it.
void share_inputs(SofteningLaw& fitted, std::vector<SofteningLaw>& draws) {
  auto row = [](const SofteningLaw& p) { return nlohmann::json::array({p.k0, p.beta_k, p.gamma_k}); };
  nlohmann::json j = {{"fitted", row(fitted)}, {"draws", nlohmann::json::array()}};
  for (const auto& d : draws) j["draws"].push_back(row(d));
  const nlohmann::json shared = distribute::from_bytes(distribute::from_root(distribute::to_bytes(j)));
  auto vec = [](const nlohmann::json& a) { return SofteningLaw(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); };
  fitted = vec(shared["fitted"]);
  draws.clear();
  for (const auto& d : shared["draws"]) draws.push_back(vec(d));
}

// Member i's identity (index, packing seed, parameters): known on every rank before any run.
EnsembleMember member_of(std::size_t i, const dem::Scene& scene, const std::vector<SofteningLaw>& draws,
                         const EnsembleOptions& o) {
  EnsembleMember m;
  m.index = static_cast<int>(i);
  m.packing_seed = o.packings ? (*o.packings)[i].scene.seed : scene.seed + i;
  m.parameters = draws[i];
  return m;
}

// Runs every member over the ranks and threads; rank 0 gets them all, in index order.
std::vector<EnsembleMember> run_members(const dem::Scene& scene, const dem::Scene& base, const SofteningLaw& fitted,
                                        const std::vector<SofteningLaw>& draws, const EnsembleOptions& o) {
  const auto n = static_cast<std::size_t>(o.members);
  const auto bytes = distribute::run_members(
      n, o.threads,
      [&](std::size_t i) {
        EnsembleMember m = member_of(i, scene, draws, o);
        run_member(m, base, fitted, o);
        nlohmann::json j = {{"run", dem::run_result_to_json(m.run)}};
        if (m.at_fit) j["at_fit"] = dem::run_result_to_json(*m.at_fit);
        return distribute::to_bytes(j);
      },
      o.progress);
  std::vector<EnsembleMember> members;
  for (std::size_t i = 0; i < n; ++i) {
    EnsembleMember m = member_of(i, scene, draws, o);
    const nlohmann::json j = distribute::from_bytes(bytes[i]);
    m.run = dem::run_result_from_json(j.at("run"));
    if (j.contains("at_fit")) m.at_fit = dem::run_result_from_json(j.at("at_fit"));
    members.push_back(std::move(m));
  }
  return members;
}

std::vector<double> uniform_grid(const dem::Scene& s) {
  const double x_end = s.x_end_fraction * s.x_max;
  std::vector<double> g;
  for (int k = 0; k <= s.curve_points; ++k) g.push_back(x_end * k / s.curve_points);
  return g;
}

}  // namespace

EnsemblePrediction predict_ensemble(const dem::Scene& scene, const SofteningLaw& fitted,
                                    const Eigen::Matrix3d& covariance, const EnsembleOptions& o) {
  if (o.members < 1) throw InputError(fmt::format("an ensemble needs at least 1 member, got {}", o.members));
  if (o.packings && o.packings->size() < static_cast<std::size_t>(o.members))
    throw InputError(fmt::format("{} stored packings for {} members: prepare at least as many packings as members",
                                 o.packings->size(), o.members));
  if (!o.packings) dem::check_seed_span(scene, static_cast<std::uint64_t>(o.members), "the ensemble's members");
  dem::Scene base = scene;
  base.deposition_stiffness = dem::deposition_stiffness(scene);  // one deposit per packing, whatever the draw
  SofteningLaw fit = fitted;
  dem::validate(dem::with_softening(base, fit));
  const bool single = o.members == 1;
  auto draws = single ? std::vector<SofteningLaw>{fit} : sample_parameters(fit, covariance, o.members, o.draw_seed);
  share_inputs(fit, draws);
  EnsembleOptions opt = o;
  opt.split_sources = o.split_sources && !single;
  EnsemblePrediction out;
  out.members = run_members(scene, base, fit, draws, opt);
  std::vector<PredictedCurve> curves, at_fit;
  for (const auto& m : out.members) {
    if (!m.complete()) {
      out.stopped.push_back(m.index);
      continue;
    }
    curves.push_back(predicted_curve_of(m.run.curve, fmt::format("member {}", m.index)));
    if (m.at_fit) at_fit.push_back(predicted_curve_of(m.at_fit->curve, fmt::format("member {} at the fit", m.index)));
  }
  const std::size_t needed = single ? 1 : 2;
  if (curves.size() < needed)
    throw NumericalError(fmt::format("{} of {} ensemble members were stopped by a stability guard (member {}: {})",
                                     out.stopped.size(), o.members, out.stopped.front(),
                                     out.members[static_cast<std::size_t>(out.stopped.front())].stop_message()));
  const std::vector<double> grid = uniform_grid(scene);
  out.band = predictive_band(curves, grid);
  if (!at_fit.empty()) {
    out.packing_band = predictive_band(at_fit, out.band.x);
    for (std::size_t k = 0; k < out.band.x.size(); ++k) {
      const double a = out.band.sd[k], b = out.packing_band->sd[k];
      out.parameter_sd.push_back(std::sqrt(std::max(0.0, a * a - b * b)));
    }
  }
  return out;
}

}  // namespace swelldem
