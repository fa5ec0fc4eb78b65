// swelldem infer — a posterior of k0, beta_k, gamma_k and tau from compression tests and measured curves.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "input_cli.hpp"
#include "option_groups.hpp"
#include "options.hpp"
#include "shipped_data.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/distribute/parallel.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/infer_report.hpp"
#include "swelldem/report/progress.hpp"
#include "swelldem/workflow/infer.hpp"

namespace swelldem::cli {

namespace {

struct InferArgs {
  InferOptions c = default_infer_options(shipped_data(""));
  SceneArgs scene{c.scene, {}};
  CompressionArgs compression = compression_args(c);
  double tau_h = -1.0;
  OutputArgs output{c.out};
  MeasuredArgs measured;
};

InferOptions infer_options(const InferArgs& o) {
  InferOptions opt = o.c;
  opt.scene = o.scene.config;
  opt.overrides = o.scene.sets;
  opt.out = o.output.out;
  if (o.tau_h != -1.0) opt.tau = o.tau_h * 3600.0;
  apply_compression_options(o.compression, opt);
  apply_measured_options(o.measured, opt);
  return opt;
}

void run_infer_command(const InferArgs& o) {
  InferOptions opt = infer_options(o);
  std::vector<std::filesystem::path> inputs = {opt.compression, opt.scene};
  for (const auto& m : opt.measured) inputs.emplace_back(m);
  std::optional<io::OutputClaim> claim;  // refused now, not after the DEM; under mpirun by rank 0 alone
  if (distribute::is_root()) claim.emplace(opt.out, io::TargetKind::folder, inputs);
  const bool quiet = o.output.quiet || o.output.json;
  report::Progress bar("DEM runs", quiet);
  opt.progress = bar.counter();
  if (!quiet && distribute::is_root()) opt.stage = [](const std::string& s) { std::fprintf(stderr, "infer: %s\n", s.c_str()); };
  InferResult r;
  const auto files = report::infer_and_write(opt, !o.output.no_plot, r);
  bar.finish();
  if (!quiet && distribute::is_root())
    for (const auto& w : report::inference_warnings(r)) std::fprintf(stderr, "infer: warning: %s\n", w.c_str());
  if (o.output.json) {
    auto j = report::inference_json(r);
    j["out"] = opt.out;
    j["files"] = files;
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("%s", report::inference_text(r, opt.out).c_str());
}

void add_infer_inputs(CLI::App& c, InferArgs& o) {
  add_compression_options(c, o.compression,
                          {"compression-test CSV or manifest (the same fit options as calibrate)",
                           "standard deviation of a measured point's own noise, in dh/h0 (besides the packing scatter)",
                           non_negative()});
  c.add_option("--measured", o.c.measured,
               "measured oedometer CSV (x or time_s/time_min/time_h; dh_h0 or dh_h0_percent); repeatable, one per curve, "
               "each with its --force")
      ->required()
      ->check(input_file());
  c.add_option("--force", o.c.forces, "plate force in N of the --measured curve in the same position; repeatable")
      ->required()
      ->check(positive());
  add_measured_options(c, o.measured, "measured curves");
  add_scene_options(c, o.scene, "scene file (TOML)", "override a scene key, key=value (repeatable)");
}

void add_infer_posterior(CLI::App& c, InferArgs& o) {
  c.add_option("--params", o.c.params,
               "parameters to infer, from k0, beta_k, gamma_k, tau, mu (the particles' friction, prior uniform on [0.1, 1]; "
               "the others stay at the compression fit's values and mu at the scene's)")
      ->capture_default_str();
  c.add_option("--tau-h", o.tau_h, "fixes tau of eq. 3, in hours (otherwise inferred for a time axis)")->check(positive());
  c.add_option("--budget", o.c.budget, "DEM member runs allowed over all curves")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  c.add_option("--members", o.c.members,
               "packings per design point, the same at every point: the packing scatter rests on about members - 1 "
               "independent deviations (raise --budget with it to keep the design's points)")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  c.add_option("--box-widen", o.c.box_widen,
               "the design box past the 0.5-99.5 % range of the compression-only posterior, on each side, as a share of "
               "that range (within the prior); widen it when the posterior sits on the box's edge")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  c.add_option("--seed", o.c.seed, "seed of the sampler")->capture_default_str();
}

}  // namespace

void add_infer(CLI::App& root) {
  auto o = std::make_shared<InferArgs>();
  o->c.threads = default_threads();
  auto* c = root.add_subcommand(
      "infer",
      "A posterior of k0, beta_k, gamma_k and tau from compression tests and measured oedometer curves. The tests "
      "enter as their likelihood over all three parameters of eq. 2; each measured curve as one lab sample around "
      "the DEM's ensemble mean, with the packing scatter and the measurement noise as its spread. A Gaussian-process "
      "emulator built on at most --budget DEM runs (a Halton design, then a round where the posterior lies) is "
      "sampled by adaptive Metropolis. Writes posterior.csv, compression_posterior.csv, predictive.csv, design.csv, "
      "scene.toml, corner.png, band_<k>.png, infer.json and report.md into --out (docs/inference.md). Warns (report.md, "
      "infer.json, stderr unless --quiet) when the packing scatter rests on few independent packings (--members) or "
      "the posterior sits on an edge of its box (--box-widen).");
  add_infer_inputs(*c, *o);
  add_infer_posterior(*c, *o);
  add_threads_option(*c, o->c.threads, "DEM runs in parallel, per MPI rank under mpirun [default: the cores this process may use]");
  add_output_options(*c, o->output,
                     {"output folder", "print the summary (infer.json) as one JSON object on stdout",
                      "no progress lines", "no PNG figures"})
      ->capture_default_str();
  c->callback([o] { run_infer_command(*o); });
}

}  // namespace swelldem::cli
