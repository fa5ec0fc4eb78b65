// The files and text of an inverse calibration (report/infer_report.hpp).
#include "swelldem/report/infer_report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "swelldem/infer/caveats.hpp"
#include "swelldem/infer/summary.hpp"
#include "swelldem/report/json_number.hpp"
#include "swelldem/report/plot.hpp"

namespace swelldem::report {
namespace {

std::string samples_csv(const infer::PosteriorSamples& s, const infer::ParameterSet& p) {
  std::string out = "chain,k0_Pa,beta_k,gamma_k,tau_s,mu,log_posterior\n";
  const Eigen::Index per_chain = s.z.rows() / std::max(1, s.chains);
  for (Eigen::Index k = 0; k < s.z.rows(); ++k) {
    const infer::ParameterValues v = p.values(s.z.row(k).transpose());
    out += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", k / per_chain, v[0], v[1], v[2], v[3], v[4],
                       s.log_density[static_cast<std::size_t>(k)]);
  }
  return out;
}

std::string predictive_csv(const InferResult& r) {
  std::string out = "curve,force_N,x,mean,lo,hi,sd\n";
  for (std::size_t c = 0; c < r.inference.curves.size(); ++c) {
    const auto b = infer::predictive_band(r.inference, c, r.noise_sd);
    for (std::size_t k = 0; k < b.x.size(); ++k)
      out += fmt::format("{},{:g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", c, r.forces[c], b.x[k], b.mean[k], b.lo[k],
                         b.hi[k], b.sd[k]);
  }
  return out;
}

std::string design_csv(const InferResult& r) {
  std::string out = "curve,point";
  const auto& p = r.inference.parameters;
  for (int i : r.inference.stiffness_index) out += "," + p.free[static_cast<std::size_t>(i)].name;
  out += ",final_mean_dh_h0\n";
  for (std::size_t c = 0; c < r.inference.curves.size(); ++c) {
    const auto& cr = r.inference.curves[c];
    for (Eigen::Index k = 0; k < cr.design.rows(); ++k) {
      out += fmt::format("{},{}", c, k);
      for (std::size_t s = 0; s < r.inference.stiffness_index.size(); ++s)
        out += fmt::format(",{:.8g}", p.free[static_cast<std::size_t>(r.inference.stiffness_index[s])].from_z(
                                          cr.design(k, static_cast<Eigen::Index>(s))));
      out += fmt::format(",{:.6g}\n", cr.design_means(k, cr.design_means.cols() - 1));
    }
  }
  return out;
}

nlohmann::json summary_json(const std::vector<infer::ParameterSummary>& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : s)
    j[p.name] = {{"mean", number_or_null(p.mean)},
                 {"sd", number_or_null(p.sd)},
                 {"ci95", {number_or_null(p.lo), number_or_null(p.hi)}},
                 {"sd_over_prior_sd", number_or_null(p.sd_ratio)},
                 {"informed", p.informed()}};
  return j;
}

nlohmann::json diagnostics_json(const InferResult& r) {
  const auto& in = r.inference;
  nlohmann::json rhat = nlohmann::json::object(), ess = nlohmann::json::object();
  for (int i = 0; i < in.parameters.dimension(); ++i) {
    rhat[in.parameters.free[static_cast<std::size_t>(i)].name] = number_or_null(in.joint.rhat[static_cast<std::size_t>(i)]);
    ess[in.parameters.free[static_cast<std::size_t>(i)].name] = number_or_null(in.joint.ess[static_cast<std::size_t>(i)]);
  }
  nlohmann::json curves = nlohmann::json::array();
  for (const auto& c : in.curves) {
    nlohmann::json rounds = nlohmann::json::array();
    for (const auto& rd : c.rounds)
      rounds.push_back({{"points", rd.points}, {"runs", rd.runs}, {"stopped", rd.stopped},
                        {"held_out_rms", number_or_null(rd.held_out_rms)}});
    curves.push_back({{"label", c.label}, {"rounds", rounds}, {"emulator_loo_rms", number_or_null(c.loo_rms)},
                      {"emulator_components", c.components}, {"packing_scatter_rms", number_or_null(c.scatter_rms)},
                      {"scatter_shrinkage", number_or_null(c.scatter.shrinkage)}, {"scatter_dof", number_or_null(c.scatter.dof)},
                      {"scatter_residuals", c.scatter.residuals}, {"scatter_residual_dof", c.scatter.residual_dof},
                      {"scatter_packings", c.scatter.packings}, {"scatter_shared_dof", c.scatter.shared_dof},
                      {"scatter_shared_fraction", number_or_null(c.scatter.shared_fraction)},
                      {"few_packings", infer::few_packings(c.scatter)}});
  }
  return {{"rhat", rhat}, {"ess", ess}, {"acceptance", number_or_null(in.joint.acceptance)},
          {"chains", in.joint.chains}, {"samples", in.joint.z.rows()}, {"curves", curves}};
}

// Per parameter: the box it was sampled in and the bound(s) its posterior sits on.
void add_box_edges(nlohmann::json& posterior, const InferResult& r) {
  for (const auto& e : infer::box_edges(r.inference)) {
    auto& j = posterior[e.name];
    j["box"] = {number_or_null(e.lo), number_or_null(e.hi)};
    j["box_bound_is_prior"] = {e.lo_is_prior, e.hi_is_prior};
    j["at_box_edge"] = e.at_lo && e.at_hi ? nlohmann::json("both")
                       : e.at_lo          ? nlohmann::json("lower")
                       : e.at_hi          ? nlohmann::json("upper")
                                          : nlohmann::json(nullptr);
  }
}

nlohmann::json priors_json(const infer::ParameterSet& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& q : p.free) j[q.name] = q.describe();
  return j;
}

// The posterior's pairs: the compression-only samples in grey under the joint ones, histograms on the diagonal.
void plot_corner(const std::filesystem::path& out, const InferResult& r) {
  const auto& in = r.inference;
  const int d = in.parameters.dimension();
  auto rows = [&](const infer::PosteriorSamples& s) {
    std::vector<std::vector<double>> v;
    for (Eigen::Index k = 0; k < s.z.rows(); k += std::max<Eigen::Index>(1, s.z.rows() / 1500)) {
      std::vector<double> row;
      for (int i = 0; i < d; ++i) row.push_back(s.z(k, i));
      v.push_back(row);
    }
    return v;
  };
  std::string body = datablock("joint", rows(in.joint));
  if (in.compression_only) body += datablock("comp", rows(*in.compression_only));
  body += fmt::format("set multiplot layout {},{} margins 0.08,0.98,0.08,0.95 spacing 0.02,0.02\n", d, d);
  body += "set tics font ',7'\nset key off\n";
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) {
      const auto& pi = in.parameters.free[static_cast<std::size_t>(i)];
      const auto& pj = in.parameters.free[static_cast<std::size_t>(j)];
      auto axis = [](const infer::Prior& p) { return p.scale == infer::Scale::log_uniform ? "ln " + p.name : p.name; };
      body += fmt::format("set xlabel {}\nset ylabel {}\n", quote(i == d - 1 ? axis(pj) : ""), quote(j == 0 ? axis(pi) : ""));
      if (j > i) {
        body += "set multiplot next\n";
        continue;
      }
      if (i == j) {
        body += fmt::format("bw = ({:.8g}) / 30.0\nset style fill solid 0.5\n", pi.z_hi() - pi.z_lo());
        body += fmt::format("plot {}$joint u (bw*floor(${}/bw)):(1.0) smooth frequency w boxes lc rgb '#1f4e9c'\n",
                            in.compression_only ? fmt::format("$comp u (bw*floor(${}/bw)):(1.0) smooth frequency w boxes lc rgb '#bbbbbb', ", i + 1) : "",
                            i + 1);
        continue;
      }
      body += fmt::format("plot {}$joint u {}:{} w d lc rgb '#1f4e9c'\n",
                          in.compression_only ? fmt::format("$comp u {}:{} w d lc rgb '#bbbbbb', ", j + 1, i + 1) : "",
                          j + 1, i + 1);
    }
  body += "unset multiplot\n";
  render(out, body, 300 * d, 300 * d);
}

void plot_band(const std::filesystem::path& out, const InferResult& r, std::size_t c) {
  const auto b = infer::predictive_band(r.inference, c, r.noise_sd);
  std::vector<std::vector<double>> band, meas;
  for (std::size_t k = 0; k < b.x.size(); ++k) band.push_back({b.x[k], b.mean[k], b.lo[k], b.hi[k]});
  const infer::CurveLikelihood l(r.curves[c], b.x, r.scene.x_max, r.noise_sd);
  const auto x = l.measured_x(infer::tau_median(r.inference));
  for (std::size_t k = 0; k < x.size(); ++k) meas.push_back({x[k], r.curves[c].dh_h0[k]});
  std::string body = datablock("band", band) + datablock("meas", meas);
  body += fmt::format("set title {}\nset xlabel 'x'\nset ylabel '{{/Symbol D}}h/h_0'\nset grid\nset key top left\n",
                      quote(fmt::format("{}: posterior predictive band for one lab sample", r.inference.curves[c].label)));
  body += "plot $band u 1:3:4 w filledcurves fc rgb '#c6dbef' fs solid 0.6 t '95 % predictive band', "
          "$band u 1:2 w l lw 2.5 lc rgb '#1f4e9c' t 'posterior mean', "
          "$meas u 1:2 w p pt 7 ps 0.6 lc rgb '#c0392b' t 'measured (x from the median tau)'\n";
  render(out, body, 900, 600);
}

std::string value_text(const std::string& name, double v) {
  if (name == "tau") return fmt::format("{:.3g} h", v / 3600.0);
  if (name == "k0") return fmt::format("{:.3g} N/m²", v);
  return fmt::format("{:.3g}", v);
}

std::string interval_text(const infer::ParameterSummary& s) {
  return fmt::format("{} [{}, {}]", value_text(s.name, s.mean), value_text(s.name, s.lo), value_text(s.name, s.hi));
}

std::string few_packings_warning(const infer::CurveReport& c, int members, int budget) {
  const auto& s = c.scatter;
  const int more = members < 8 ? 8 : 2 * members;
  return fmt::format(
      "{}: the packing scatter rests on {:.2g} effective degrees of freedom, fewer than {:g} (about 8 independent "
      "packings): {} packings, {:.0f} % of the residuals' sum of squares a deviation each packing keeps at every "
      "design point (its {} member residuals count as {} only for packings independent between points). A variance from ν degrees of freedom is uncertain "
      "by about √(2/ν) = {:.0f} %, and the intervals may be too narrow. Give more packings: --members {} with "
      "--budget {} keeps the design's points.",
      c.label, s.dof, infer::kFewPackingDof, s.packings, 100 * s.shared_fraction, s.residuals, s.residual_dof,
      100 * std::sqrt(2.0 / std::max(s.dof, 1e-300)), more,
      static_cast<int>(std::ceil(static_cast<double>(budget) * more / members)));
}

std::string box_edge_warning(const infer::BoxEdge& e, const infer::Prior& prior, double box_widen, bool design_box) {
  const std::string box = design_box ? "design box" : "prior range";
  const std::string where =
      e.at_lo && e.at_hi ? fmt::format("spans its whole {}", box)
                         : fmt::format("sits on the {} edge of its {} ({})", e.at_lo ? "lower" : "upper", box,
                                       value_text(e.name, e.at_lo ? e.lo : e.hi));
  std::string s = fmt::format("{}: the posterior {} (box [{}, {}]; median {}, 95 % [{}, {}]): the result is the box's, "
                              "not the data's. ",
                              e.name, where, value_text(e.name, e.lo), value_text(e.name, e.hi), value_text(e.name, e.median),
                              value_text(e.name, e.ci_lo), value_text(e.name, e.ci_hi));
  const bool prior_bound = (e.at_lo && e.lo_is_prior) || (e.at_hi && e.hi_is_prior);
  const bool widen_helps = design_box && ((e.at_lo && !e.lo_is_prior) || (e.at_hi && !e.hi_is_prior));
  if (widen_helps)
    s += fmt::format("Widen the design box with --box-widen (now {:g}; e.g. --box-widen {:g}).", box_widen,
                     2 * std::max(box_widen, 0.25));
  if (prior_bound)
    s += fmt::format("{}The bound is the prior's own ({}), which no option widens: check the inputs and the model "
                     "(docs/inference.md).",
                     widen_helps ? " " : "", prior.describe());
  return s;
}

// One line per parameter: prior → compression only → joint, and what the curves did to it.
std::vector<std::string> movement_lines(const InferResult& r) {
  const auto joint = infer::summarise(r.inference.joint, r.inference.parameters);
  std::vector<infer::ParameterSummary> comp;
  if (r.inference.compression_only) comp = infer::summarise(*r.inference.compression_only, r.inference.parameters);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < joint.size(); ++i) {
    const auto& j = joint[i];
    std::string line = fmt::format("{}: {}", j.name, interval_text(j));
    if (!comp.empty() && j.name != "tau") {
      const double narrowing = (comp[i].hi - comp[i].lo) / std::max(j.hi - j.lo, 1e-300);
      line += fmt::format(" (tests alone: {}; the curve{} narrowed the 95 % interval {:.2g}-fold)", interval_text(comp[i]),
                          r.curves.size() > 1 ? "s" : "", narrowing);
    }
    line += j.informed() ? "" : fmt::format(" — stayed at its prior ({}: posterior sd {:.0f} % of the prior's)",
                                            r.inference.parameters.free[i].describe(), 100 * j.sd_ratio);
    out.push_back(line);
  }
  return out;
}

}  // namespace

namespace {

nlohmann::json correlations_json(const InferResult& r) {
  const Eigen::MatrixXd c = infer::correlations(r.inference.joint);
  nlohmann::json names = nlohmann::json::array(), m = nlohmann::json::array();
  for (const auto& p : r.inference.parameters.free) names.push_back(p.name);
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < c.cols(); ++j) row.push_back(number_or_null(c(i, j)));
    m.push_back(row);
  }
  return {{"names", names}, {"matrix", m}, {"coordinates", "z: ln of log-uniform parameters, the value otherwise"}};
}

nlohmann::json inputs_json(const InferResult& r) {
  nlohmann::json measured = nlohmann::json::array();
  for (std::size_t c = 0; c < r.measured.size(); ++c)
    measured.push_back({{"file", r.measured[c].file}, {"sha256", r.measured[c].sha256}, {"force_N", r.forces[c]}});
  return {{"compression", {{"file", r.compression.file}, {"sha256", r.compression.sha256}}},
          {"scene", {{"file", r.scene_file.file}, {"sha256", r.scene_file.sha256}}},
          {"measured", measured},
          {"overrides", r.overrides}};
}

std::string markdown_table(const InferResult& r) {
  const auto joint = infer::summarise(r.inference.joint, r.inference.parameters);
  std::vector<infer::ParameterSummary> comp;
  if (r.inference.compression_only) comp = infer::summarise(*r.inference.compression_only, r.inference.parameters);
  std::string s = "| parameter | prior | compression tests alone | tests and curve(s) | informed by the data |\n";
  s += "|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < joint.size(); ++i)
    s += fmt::format("| {} | {} | {} | {} | {} |\n", joint[i].name, r.inference.parameters.free[i].describe(),
                     comp.empty() || joint[i].name == "tau" ? "—" : interval_text(comp[i]), interval_text(joint[i]),
                     joint[i].informed() ? "yes" : fmt::format("no (sd {:.0f} % of the prior's)", 100 * joint[i].sd_ratio));
  return s;
}

std::string diagnostics_markdown(const InferResult& r) {
  const auto& in = r.inference;
  std::string s = fmt::format("{} DEM member runs (budget {}), {} packings per design point, {:.0f} s in all.\n\n",
                              in.model_runs, r.budget, in.members, r.wall_s);
  s += "| curve | round | points | runs | stopped | emulator error at these held-out runs (RMS Δh/h0) |\n|---|---|---|---|---|---|\n";
  for (const auto& c : in.curves)
    for (std::size_t k = 0; k < c.rounds.size(); ++k)
      s += fmt::format("| {} | {} | {} | {} | {} | {} |\n", c.label, k + 1, c.rounds[k].points, c.rounds[k].runs,
                       c.rounds[k].stopped,
                       std::isfinite(c.rounds[k].held_out_rms) ? fmt::format("{:.2g}", c.rounds[k].held_out_rms) : "—");
  s += "\n| curve | packing scatter (RMS sd) | its shrinkage | its effective dof (packings, residuals) | emulator LOO "
       "error | components |\n|---|---|---|---|---|---|\n";
  for (const auto& c : in.curves)
    s += fmt::format("| {} | {:.2g} | {:.2f} | {:.2g} ({}, {}) | {:.2g} | {} |\n", c.label, c.scatter_rms, c.scatter.shrinkage,
                     c.scatter.dof, c.scatter.packings, c.scatter.residuals, c.loo_rms, c.components);
  s += "\nThe held-out and LOO errors include the scatter of a mean of the design's packings (about the packing "
       "scatter / √m); an error near that is the emulator doing as well as its runs allow.\n\n";
  s += "| parameter | split R̂ | effective sample size |\n|---|---|---|\n";
  for (int i = 0; i < in.parameters.dimension(); ++i)
    s += fmt::format("| {} | {:.3f} | {:.0f} |\n", in.parameters.free[static_cast<std::size_t>(i)].name,
                     in.joint.rhat[static_cast<std::size_t>(i)], in.joint.ess[static_cast<std::size_t>(i)]);
  return s;
}

}  // namespace

std::vector<std::string> inference_warnings(const InferResult& r) {
  const auto& in = r.inference;
  std::vector<std::string> out;
  for (const auto& c : in.curves)
    if (infer::few_packings(c.scatter)) out.push_back(few_packings_warning(c, in.members, r.budget));
  const auto edges = infer::box_edges(in);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!edges[i].at_edge()) continue;
    const bool design_box = std::find(in.stiffness_index.begin(), in.stiffness_index.end(), static_cast<int>(i)) !=
                            in.stiffness_index.end();
    out.push_back(box_edge_warning(edges[i], in.parameters.free[i], in.box_widen, design_box));
  }
  return out;
}

namespace {

std::string report_markdown(const InferResult& r, const std::vector<std::string>& files, bool plots) {
  std::string s = "# swelldem infer — posterior of the stiffness law and tau\n\n";
  s += fmt::format("{}; {} measured curve(s).\n\n## What moved\n\n", r.date, r.curves.size());
  for (const auto& line : movement_lines(r)) s += fmt::format("- {}\n", line);
  s += fmt::format("\n{}\n", markdown_table(r));
  if (const auto warnings = inference_warnings(r); !warnings.empty()) {
    s += "## Warnings\n\n";
    for (const auto& w : warnings) s += fmt::format("- {}\n", w);
    s += "\n";
  }
  s += fmt::format("The fit of eq. 2 alone (`swelldem fit`) gives k0 = {:.4g} N/m², beta_k = {:.4g}{}, gamma_k = {:.4g}; "
                   "its intervals are conditional on its beta_k when that is fixed. Here the compression tests enter as "
                   "their likelihood over all three parameters.\n\n",
                   r.fit.k0(), r.fit.beta_k(), r.fit.parameters.beta_k.fixed ? " (fixed)" : "", r.fit.gamma_k());
  for (const auto& n : r.notes) s += fmt::format("- {}\n", n);
  if (plots) {
    s += "\n## Figures\n\n![corner plot: compression tests alone (grey) and with the curves (blue)](corner.png)\n\n";
    for (std::size_t c = 0; c < r.curves.size(); ++c) s += fmt::format("![{}](band_{}.png)\n\n", r.inference.curves[c].label, c);
  }
  s += "\n## Diagnostics\n\n" + diagnostics_markdown(r);
  s += "\n## Files\n\n";
  for (const auto& f : files) s += "- `" + f + "`\n";
  s += "\nHow the posterior is made and what it ignores: docs/inference.md of swelldem.\n";
  return s;
}

}  // namespace

nlohmann::json inference_json(const InferResult& r) {
  nlohmann::json j;
  j["date"] = r.date;
  j["posterior"] = summary_json(infer::summarise(r.inference.joint, r.inference.parameters));
  add_box_edges(j["posterior"], r);
  if (r.inference.compression_only)
    j["compression_only"] = summary_json(infer::summarise(*r.inference.compression_only, r.inference.parameters));
  j["priors"] = priors_json(r.inference.parameters);
  j["fixed"] = {{"k0", r.inference.parameters.k0}, {"beta_k", r.inference.parameters.beta_k},
                {"gamma_k", r.inference.parameters.gamma_k}, {"tau", r.inference.parameters.tau}};
  j["correlations"] = correlations_json(r);
  j["dem_runs"] = r.inference.model_runs;
  j["budget"] = r.budget;
  j["wall_s"] = r.wall_s;
  j["ranks"] = r.ranks;
  j["threads"] = r.threads;
  j["noise_sd"] = r.noise_sd;
  j["seed"] = r.seed;
  j["diagnostics"] = diagnostics_json(r);
  j["inputs"] = inputs_json(r);
  j["notes"] = r.notes;
  j["warnings"] = inference_warnings(r);
  j["members"] = r.inference.members;
  j["box_widen"] = r.inference.box_widen;
  return j;
}

std::vector<std::string> write_inference(const io::OutputDir& out, const InferResult& r, bool plots) {
  std::vector<std::string> files;
  auto write = [&](const std::string& name, const std::string& text) {
    out.write(name, text);
    files.push_back(name);
  };
  write("posterior.csv", samples_csv(r.inference.joint, r.inference.parameters));
  if (r.inference.compression_only)
    write("compression_posterior.csv", samples_csv(*r.inference.compression_only, r.inference.parameters));
  write("predictive.csv", predictive_csv(r));
  write("design.csv", design_csv(r));
  write("scene.toml", dem::to_toml(r.scene));
  if (plots) {
    plot_corner(out.path("corner.png"), r);
    files.push_back("corner.png");
    for (std::size_t c = 0; c < r.curves.size(); ++c) {
      plot_band(out.path(fmt::format("band_{}.png", c)), r, c);
      files.push_back(fmt::format("band_{}.png", c));
    }
  }
  files.push_back("infer.json");
  files.push_back("report.md");
  out.write("infer.json", inference_json(r).dump(2) + "\n");
  out.write("report.md", report_markdown(r, files, plots));
  return files;
}

std::string inference_text(const InferResult& r, const std::string& out) {
  std::string s = "swelldem infer\n";
  for (const auto& line : movement_lines(r)) s += fmt::format("  {}\n", line);
  s += fmt::format("  {} DEM runs (budget {}); report: {}/report.md ({:.1f} s, ranks: {}, threads: {})\n",
                   r.inference.model_runs, r.budget, out, r.wall_s, r.ranks, r.threads);
  return s;
}

std::vector<std::string> infer_and_write(const InferOptions& o, bool plots, InferResult& r) {
  const auto start = std::chrono::steady_clock::now();
  r = infer_posterior(o);
  io::OutputDir out(o.out);
  std::vector<std::string> files = write_inference(out, r, plots);
  out.commit();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return files;
}

}  // namespace swelldem::report
