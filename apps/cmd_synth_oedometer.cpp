// swelldem synth-oedometer — makes the shipped example "measured" curve
// (data/oedometer/): a DEM run on another packing seed, put on a time axis by
// eq. 3 and given seeded noise. See data/README.md.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/run_report.hpp"
#include "swelldem/workflow/synthetic_oedometer.hpp"
#include "option_groups.hpp"
#include "options.hpp"
#include "shipped_data.hpp"

namespace swelldem::cli {

void add_synth_oedometer(CLI::App& root) {
  struct Options {
    SceneArgs scene{shipped_data("scenes/oedometer.toml"), {"seed=7"}};
    SyntheticOedometerOptions s;
    OutputArgs output;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand("synth-oedometer",
                                "Make a synthetic measured oedometer curve (time_h, dh_h0_percent) from a DEM run: "
                                "x mapped to time by eq. 3, Gaussian noise added. For examples and tests only.");
  add_scene_options(*c, o->scene, "scene file (TOML)", "scene overrides key=value (repeatable) [default: seed=7, another packing]");
  c->add_option("--tau-h", o->s.tau_h, "tau of eq. 3, hours")->capture_default_str()->check(positive());
  c->add_option("--t-end-h", o->s.t_end_h, "last sample time, hours")->capture_default_str()->check(positive());
  c->add_option("--dt-h", o->s.dt_h, "sampling interval, hours")->capture_default_str()->check(positive());
  c->add_option("--noise", o->s.noise, "standard deviation of the noise on dh/h0 (fraction)")
      ->capture_default_str()
      ->check(non_negative());
  c->add_option("--noise-seed", o->s.noise_seed, "seed of the noise")->capture_default_str();
  add_output_options(*c, o->output, {"output CSV", "", "no progress line", ""})->required();
  c->callback([o] {
    dem::SceneSources sources;  // file:line of each key, for validate's refusals
    const dem::Scene scene = dem::load_scene(o->scene.config, o->scene.sets, &sources);
    dem::validate(scene, sources);
    check_synthetic_oedometer(scene, o->s);  // before the DEM: a --t-end-h beyond the run's x range
    io::OutputFile out(o->output.out, {o->scene.config});
    report::Progress bar("synth-oedometer", o->output.quiet);
    dem::RunOptions ro;
    ro.progress = report::run_progress(bar);
    const auto run = dem::run_oedometer(scene, ro);
    bar.finish();
    if (!run.complete) throw NumericalError(run.stop_message);
    out.write(synthetic_oedometer_csv(run, scene.x_max, o->s));
    out.commit();
    std::printf("wrote %s (DEM seed %llu, F = %g N, tau = %g h, noise %g)\n", o->output.out.c_str(),
                static_cast<unsigned long long>(scene.seed), scene.force, o->s.tau_h, o->s.noise);
  });
}

}  // namespace swelldem::cli
