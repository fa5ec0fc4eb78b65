// Tests of the inverse calibration workflow and its command (include/swelldem/workflow/infer.hpp,
// report/infer_report.hpp, apps/cmd_infer.cpp) on a scene of 24 particles.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/files.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/fit/synthetic.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/infer_report.hpp"
#include "swelldem/workflow/infer.hpp"
#include "swelldem/workflow/synthetic_oedometer.hpp"

namespace fs = std::filesystem;

namespace swelldem {
namespace {

const SofteningLaw kTruth(3.6e8, 0.05, 14.0);

dem::Scene tiny_scene() {
  dem::Scene s;
  s.n_particles = 24;
  s.width = 4e-3;
  s.force = 0.2;
  return s;
}

// Compression tests and a measured curve (another packing than the model's, seed 77) made with
// kTruth, the curve at F = 0.2 N on a time axis with tau = 6 h.
InferOptions tiny_options(const fs::path& dir) {
  fs::create_directories(dir);
  io::write_file_atomic(dir / "tiny.toml", dem::to_toml(tiny_scene()));
  fit::SyntheticOptions so;
  so.k0 = kTruth.k0;
  so.beta_k = kTruth.beta_k;
  so.gamma_k = kTruth.gamma_k;
  io::write_file_atomic(dir / "tests.csv", fit::compression_csv(fit::synthesize_compression(so), fit::CsvUnits::um_N_percent));
  dem::Scene truth = dem::with_softening(tiny_scene(), kTruth);
  truth.seed = 77;
  truth.driver = dem::Driver::quasi_static;
  truth.qs_tolerance = 1e-2;
  truth.curve_points = 25;
  const dem::RunResult run = dem::run_oedometer(truth, {});
  io::write_file_atomic(dir / "measured.csv", synthetic_oedometer_csv(run, truth.x_max, {}));
  InferOptions o = default_infer_options(SWELLDEM_SOURCE_DIR "/data");
  o.compression = (dir / "tests.csv").string();
  o.scene = (dir / "tiny.toml").string();
  o.measured = {(dir / "measured.csv").string()};
  o.forces = {0.2};
  o.params = "k0,beta_k,gamma_k";
  o.tau = 6.0 * 3600.0;
  o.noise_sd = 1e-3;
  o.members = 2;
  o.budget = 50;
  o.samples = 3000;
  return o;
}

TEST(InferWorkflow, IntervalsHoldTheTruthAndTheBitsDoNotDependOnThreads) {
  const fs::path dir = test::scratch_dir("infer_workflow");
  InferOptions o = tiny_options(dir);
  o.threads = 1;
  o.out = (dir / "one").string();
  InferResult one;
  report::infer_and_write(o, false, one);
  o.threads = 2;
  o.out = (dir / "two").string();
  InferResult two;
  report::infer_and_write(o, false, two);
  EXPECT_LE(one.inference.model_runs, 50);
  EXPECT_EQ(test::read_file(dir / "one" / "posterior.csv"), test::read_file(dir / "two" / "posterior.csv"));
  EXPECT_EQ(test::read_file(dir / "one" / "design.csv"), test::read_file(dir / "two" / "design.csv"));
  const auto j = nlohmann::json::parse(test::read_file(dir / "one" / "infer.json"));
  const std::vector<std::pair<std::string, double>> truth = {
      {"k0", kTruth.k0}, {"beta_k", kTruth.beta_k}, {"gamma_k", kTruth.gamma_k}};
  for (const auto& [name, value] : truth) {
    const auto ci = j.at("posterior").at(name).at("ci95");
    EXPECT_LT(ci[0].get<double>(), value) << name;
    EXPECT_GT(ci[1].get<double>(), value) << name;
  }
  EXPECT_EQ(j.at("dem_runs").get<int>(), one.inference.model_runs);
  EXPECT_TRUE(j.at("diagnostics").at("curves")[0].at("rounds")[1].at("held_out_rms").is_number());
  const std::string md = test::read_file(dir / "one" / "report.md");
  EXPECT_NE(md.find("## What moved"), std::string::npos);
  // Two packings shared by every design point: one independent deviation, whatever the count of
  // residuals, and the report says so with what to do.
  const auto& curve = j.at("diagnostics").at("curves")[0];
  EXPECT_EQ(curve.at("scatter_packings").get<int>(), 2);
  EXPECT_EQ(curve.at("scatter_shared_dof").get<int>(), 1);
  EXPECT_GT(curve.at("scatter_residual_dof").get<int>(), 10);
  EXPECT_GE(curve.at("scatter_dof").get<double>(), 1.0 - 1e-9);
  EXPECT_LT(curve.at("scatter_dof").get<double>(), curve.at("scatter_residual_dof").get<double>());
  EXPECT_TRUE(curve.at("few_packings").get<bool>());
  ASSERT_FALSE(j.at("warnings").empty());
  EXPECT_NE(j.at("warnings")[0].get<std::string>().find("--members 8"), std::string::npos);
  EXPECT_NE(md.find("## Warnings"), std::string::npos);
  for (const auto& [name, value] : truth) {
    const auto& p = j.at("posterior").at(name);
    EXPECT_LT(p.at("box")[0].get<double>(), p.at("box")[1].get<double>()) << name;
    EXPECT_TRUE(p.at("at_box_edge").is_null() || p.at("at_box_edge").is_string()) << name;
  }
}

// An inferred mu is the particles' friction of that run (the walls' stays the scene's), and it
// changes the DEM's curve; a run without mu keeps the scene's.
TEST(InferWorkflow, ARunsFrictionReachesTheDem) {
  dem::Scene scene = tiny_scene();
  scene.driver = dem::Driver::quasi_static;
  scene.qs_tolerance = 1e-2;
  scene.curve_points = 10;
  const std::vector<dem::Packing> packings = {dem::prepare(scene)};
  DemForwardModel model(scene, &packings, 1, {});
  EXPECT_DOUBLE_EQ(model.scene_of({kTruth, 0, 0.2}).mu, 0.2);
  EXPECT_DOUBLE_EQ(model.scene_of({kTruth, 0, 0.2}).mu_wall, scene.mu_wall);
  EXPECT_DOUBLE_EQ(model.scene_of({kTruth, 0, std::nullopt}).mu, scene.mu);
  const auto curves = model.curves({{kTruth, 0, 0.05}, {kTruth, 0, 0.9}});
  ASSERT_TRUE(curves[0] && curves[1]);
  EXPECT_GT((*curves[0] - *curves[1]).cwiseAbs().maxCoeff(), 1e-4);
}

// The warnings go to stderr, unless --quiet.
TEST(CliInfer, WarnsOfFewPackingsOnStderrUnlessQuiet) {
  const fs::path dir = test::scratch_dir("infer_warnings");
  const InferOptions o = tiny_options(dir);
  const std::string args = "infer --no-plot --compression " + o.compression + " --config " + o.scene + " --measured " +
                           o.measured[0] + " --force 0.2 --params k0 --tau-h 6 --noise-sd 0.001 --members 2 --budget 18 "
                           "--threads 1 --out ";
  // stderr alone: the program's stdout to /dev/null inside the subshell.
  const auto stderr_of = [&](const std::string& rest) {
    return test::run_command("(" + test::cli_path() + " " + args + rest + " 2>&1 >/dev/null)");
  };
  const auto loud = stderr_of((dir / "loud").string());
  EXPECT_EQ(loud.status, 0) << loud.out;
  EXPECT_NE(loud.out.find("infer: warning: F = 0.2 N: the packing scatter rests on"), std::string::npos) << loud.out;
  EXPECT_NE(loud.out.find("--members 8 with --budget 72"), std::string::npos) << loud.out;
  const auto quiet = stderr_of((dir / "quiet").string() + " --quiet");
  EXPECT_EQ(quiet.status, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find("warning"), std::string::npos) << quiet.out;
}

// Each refusal exits 2 with the option named, before any DEM run (the folder is not made).
TEST(CliInfer, RefusesWithTheOptionNamed) {
  const fs::path dir = test::scratch_dir("infer_refusals");
  const InferOptions o = tiny_options(dir);
  const std::string base = "infer --quiet --no-plot --compression " + o.compression + " --config " + o.scene + " --out " +
                           (dir / "out").string();
  const std::string m = " --measured " + o.measured[0];
  struct Case {
    std::string args, option;
  };
  const std::vector<Case> cases = {
      {m + m + " --force 0.2", "--force"},
      {m + " --force 0.2 --budget 30", "--budget"},
      {m + " --force 0.2 --params k0,porosity", "--params"},
      {m + " --force 0.2 --params k0,beta_k", "--params"},  // a time axis without tau
  };
  for (const auto& c : cases) {
    const auto r = test::run_cli(base + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.option), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.args;
  }
}

}  // namespace
}  // namespace swelldem
