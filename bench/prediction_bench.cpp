// Coverage of the ensemble's predictive band (plain executable, never run by ctest).
//
//   prediction_bench coverage [F] [curves] [members]
//     The ensemble of `swelldem calibrate` on the shipped compression data (the fit's parameters
//     and covariance, `members` members, default 32, quasi-static driver at qs_tolerance 1e-2 and
//     25 points) at plate force F (default 0.5 N), against `curves` (default 20) synthetic
//     measured curves: DEM runs of packings the ensemble does not use (seeds 10001, 10002, ...)
//     with the TRUE parameters of the shipped data (k0 = 4.29e8 N/m², beta_k = 0.01,
//     gamma_k = 12) plus Gaussian noise of sd 1.5e-3, on the band's x grid. Prints, per curve and
//     on average, the fraction of points inside the 95 % band and the RMSE against the ensemble
//     mean; also the curves without their noise in that band, and the noisy curves in the band
//     that holds the noise (calibrate --noise-sd). A band that holds the truth about 95 % of the
//     time is honest; one that holds everything is too wide.
//
//   prediction_bench members [F] [max_members]
//     Run time against error of the ensemble's answer: `max_members` (default 64) members with the
//     TRUE parameters (no parameter draws, so the members differ by their packing alone) at plate
//     force F (0.5 N or 5 N: the forces with a stored seed mean), and for N = 4, 8, 16, ... members
//     (the first N) the CPU they cost, the RMSE of their mean against the stored many-seed mean
//     (bench/reference), the standard error that N packings' mean can claim, and the band's mean
//     half-width. It says how many members a prediction needs for its mean to be good to a given
//     error, and what that costs.
//
//   prediction_bench size3d [F] [members] [n ...]
//     How the 3D cell's prediction depends on its size: for each grain count n (default 1000 4000)
//     an ensemble of `members` (default 8) members with the TRUE parameters (no draws: they differ by
//     their packing, seeds 1..members) in the 16 mm cylinder at plate force F (default 0.5 N),
//     calibrate's quasi-static driver; then the 2D layer at the same stress (F over the cylinder's
//     cross-section, the 2D force from that stress as calibrate --stress-kpa makes it). Per row: the
//     CPU time per member (preparation and swelling), h0, the ensemble mean of dh/h0 at x = 0.25 and
//     at the end of swelling, the standard error of that mean and the members' sd there.
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "seed_mean_reference.hpp"
#include "swelldem/workflow/calibrate.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/distribute/parallel.hpp"
#include "swelldem/random.hpp"

using namespace swelldem;

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The shipped scene with calibrate's swelling settings (quasi-static, qs_tolerance 1e-2, 25 points) at F.
dem::Scene ensemble_scene(const CalibrateOptions& defaults, double force) {
  dem::Scene scene = dem::load_scene(defaults.scene);
  scene.driver = dem::Driver::quasi_static;
  scene.qs_tolerance = 1e-2;
  scene.curve_points = 25;
  scene.force = force;
  return scene;
}

void coverage(double force, int curves, int members) {
  const CalibrateOptions defaults = default_calibrate_options(SWELLDEM_SOURCE_DIR "/data");
  const dem::Scene scene = ensemble_scene(defaults, force);
  const auto data = fit::read_compression_csv(defaults.compression, defaults.compression_options);
  const fit::FitResult fr = fit::fit_stiffness(data, defaults.fit);
  const SofteningLaw fitted = fr.law();
  EnsembleOptions eo;
  eo.members = members;
  eo.threads = default_threads();
  eo.split_sources = false;
  const double c0 = cpu_seconds();
  const EnsemblePrediction e = predict_ensemble(scene, fitted, fr.covariance, eo);
  std::printf("coverage of the 95 %% band at F = %g N: %d members (%d complete; fit k0 = %.4g, gamma_k = %.4g), %.1f s "
              "CPU; %d synthetic measured curves (seeds 10001-%d, true parameters, noise sd 1.5e-3)\n",
              force, members, e.band.members, fr.k0(), fr.gamma_k(), cpu_seconds() - c0, curves, 10000 + curves);
  std::vector<dem::RunResult> truth(static_cast<std::size_t>(curves));
  parallel_for(truth.size(), default_threads(), [&](std::size_t i) {
    dem::Scene t = scene;  // the true parameters of the shipped data: the scene file's
    t.seed = 10001 + i;
    truth[i] = dem::run_oedometer(t, dem::RunOptions{});
  });
  // "inside": the measurement (the curve plus noise) in calibrate's default band, the DEM's alone;
  // "noiseless": the curve itself in that band; "noise_sd": the measurement in the band that also
  // holds the noise (calibrate --noise-sd 1.5e-3, the noise these curves were made with).
  const PredictiveBand noisy = with_measurement_noise(e.band, 1.5e-3);
  std::printf("%8s %10s %10s %10s %10s %10s\n", "seed", "inside", "rmse", "bias", "noiseless", "noise_sd");
  double sum_inside = 0, sum_rmse = 0, sum_clean = 0, sum_noisy = 0;
  int used = 0;
  for (int i = 0; i < curves; ++i) {
    if (!truth[i].complete) {
      std::printf("%8d stopped: %s\n", 10001 + i, truth[i].stop_message.c_str());
      continue;
    }
    Rng noise(424242 + static_cast<std::uint64_t>(i));
    MeasuredCurve m, clean;
    m.file = fmt::format("synthetic seed {}", 10001 + i);
    for (std::size_t k = 1; k < truth[i].curve.size(); ++k) {
      m.x.push_back(truth[i].curve[k].x);
      m.dh_h0.push_back(truth[i].curve[k].dh_h0 + 1.5e-3 * noise.normal());
      m.line.push_back(static_cast<long>(k + 1));
    }
    clean = m;
    for (std::size_t k = 1; k < truth[i].curve.size(); ++k) clean.dh_h0[k - 1] = truth[i].curve[k].dh_h0;
    CompareOptions co;
    co.x_max = scene.x_max;
    const BandComparison c = compare_with_band(m, e.band, co);
    const double clean_inside = compare_with_band(clean, e.band, co).inside_fraction;
    const double noisy_inside = compare_with_band(m, noisy, co).inside_fraction;
    std::printf("%8d %10.3f %10.5f %+10.5f %10.3f %10.3f\n", 10001 + i, c.inside_fraction, c.against_mean.rmse,
                c.against_mean.bias, clean_inside, noisy_inside);
    sum_inside += c.inside_fraction;
    sum_clean += clean_inside;
    sum_noisy += noisy_inside;
    sum_rmse += c.against_mean.rmse;
    ++used;
  }
  std::printf("mean over %d curves: %.3f of the points inside the band (target 0.90-0.99), RMSE against the mean %.5f; "
              "without the noise %.3f; in the band with --noise-sd 1.5e-3 %.3f\n",
              used, sum_inside / used, sum_rmse / used, sum_clean / used, sum_noisy / used);
}

// The first n members' curves, summarised on the reference's x grid (inside every curve's range).
PredictiveBand band_of_first(const EnsemblePrediction& e, std::size_t n, const std::vector<double>& grid) {
  std::vector<PredictedCurve> curves;
  for (std::size_t i = 0; i < n; ++i) curves.push_back(predicted_curve_of(e.members[i].run.curve));
  return predictive_band(curves, grid);
}

// An ensemble of `members` packings (seeds 1..members) at the scene's own parameters, no draws:
// the members differ by their packing alone. With the CPU and wall seconds it took.
struct TruthEnsemble {
  EnsemblePrediction prediction;
  double cpu = 0.0, wall = 0.0;
  int threads = 1;
};
TruthEnsemble truth_ensemble(const dem::Scene& scene, int members) {
  EnsembleOptions eo;
  eo.members = members;
  eo.threads = default_threads();
  eo.split_sources = false;
  const SofteningLaw truth(scene.k0, scene.beta_k, scene.gamma_k);
  const double c0 = cpu_seconds();
  const auto w0 = std::chrono::steady_clock::now();
  TruthEnsemble t{predict_ensemble(scene, truth, Eigen::Matrix3d::Zero(), eo), 0.0, 0.0, eo.threads};
  t.cpu = cpu_seconds() - c0;
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  return t;
}

void members_study(double force, int max_members) {
  const dem::Scene scene = ensemble_scene(default_calibrate_options(SWELLDEM_SOURCE_DIR "/data"), force);
  const bench::SeedMean ref = bench::read_seed_mean(force);
  const TruthEnsemble t = truth_ensemble(scene, max_members);
  const EnsemblePrediction& e = t.prediction;
  const double cpu = t.cpu, wall = t.wall;
  if (!e.stopped.empty()) {
    std::printf("%zu members stopped on a guard; the study needs them all\n", e.stopped.size());
    std::exit(1);
  }
  const double per_member = cpu / max_members;
  std::printf("members against error at F = %g N: %d members with the true parameters (seeds 1-%d), %.1f s CPU "
              "(%.2f s per member: preparation and swelling), %.1f s wall on %d threads; reference: %.0f-seed mean\n",
              force, max_members, max_members, cpu, per_member, wall, t.threads, ref.seeds);
  std::printf("%8s %10s %12s %12s %12s\n", "members", "CPU s", "rmse(mean)", "se(mean)", "half-width");
  for (int n = 4; n <= max_members; n *= 2) {
    const PredictiveBand b = band_of_first(e, static_cast<std::size_t>(n), ref.x);
    double sq = 0, se2 = 0, half = 0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      while (k < ref.x.size() && ref.x[k] < b.x[i]) ++k;  // b.x is a subset of ref.x
      const double d = b.mean[i] - ref.mean[k];
      sq += d * d;
      se2 += b.sd[i] * b.sd[i] / n + ref.sd[k] * ref.sd[k] / ref.seeds;
      half += b.hi[i] - b.mean[i];
    }
    const double m = static_cast<double>(b.x.size());
    std::printf("%8d %10.1f %12.5f %12.5f %12.5f\n", n, per_member * n, std::sqrt(sq / m), std::sqrt(se2 / m), half / m);
  }
}

}  // namespace

// One row of the size study: the ensemble of `scene` with the true parameters.
void size_row(const char* what, const dem::Scene& scene, int members) {
  const TruthEnsemble t = truth_ensemble(scene, members);
  const EnsemblePrediction& e = t.prediction;
  const double cpu = t.cpu, wall = t.wall;
  const PredictiveBand& b = e.band;
  std::size_t quarter = 0;
  while (quarter + 1 < b.x.size() && b.x[quarter] < 0.25) ++quarter;
  double h0 = 0;
  for (const EnsembleMember& m : e.members) h0 += m.run.h0 / static_cast<double>(e.members.size());
  const std::size_t end = b.x.size() - 1;
  std::printf("%-4s %7d %4d/%-4d %8.2f %8.1f %8.3f %9.5f %9.5f %9.5f %9.5f   (x = %.3f, %.3f; %.0f s wall, %d threads)\n",
              what, scene.n_particles, b.members, members, scene.force, cpu / members, 1e3 * h0, b.mean[quarter],
              b.mean[end], b.sd[end] / std::sqrt(static_cast<double>(b.members)), b.sd[end], b.x[quarter], b.x[end],
              wall, t.threads);
}

void size_study(double force, int members, const std::vector<int>& counts) {
  const CalibrateOptions defaults = default_calibrate_options(SWELLDEM_SOURCE_DIR "/data");
  dem::Scene cell = ensemble_scene(defaults, force);
  cell.dimension = 3;
  std::printf("the 3D cell (16 mm cylinder) at F = %g N against its grain count, %d members each (true parameters, "
              "packings 1-%d), and the 2D layer at the same stress\n%-4s %7s %9s %8s %8s %8s %9s %9s %9s %9s\n",
              force, members, members, "dim", "grains", "complete", "F_N", "cpu/mem", "h0_mm", "mean@.25", "mean_end",
              "se_end", "sd_end");
  for (int n : counts) {
    cell.n_particles = n;
    size_row("3D", cell, members);
  }
  const double stress = force / dem::plate_area(cell);
  dem::Scene layer = ensemble_scene(defaults, force);
  layer.force = force_from_stress(layer, stress);
  size_row("2D", layer, members);
  std::printf("stress %.4g kPa\n", 1e-3 * stress);
}

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const std::string mode = argc > 1 ? argv[1] : "";
  const double force = argc > 2 ? std::atof(argv[2]) : 0.5;
  if (mode == "coverage") {
    coverage(force, argc > 3 ? std::atoi(argv[3]) : 20, argc > 4 ? std::atoi(argv[4]) : 32);
  } else if (mode == "members") {
    members_study(force, argc > 3 ? std::atoi(argv[3]) : 64);
  } else if (mode == "size3d") {
    std::vector<int> counts;
    for (int a = 4; a < argc; ++a) counts.push_back(std::atoi(argv[a]));
    size_study(force, argc > 3 ? std::atoi(argv[3]) : 8, counts.empty() ? std::vector<int>{1000, 4000} : counts);
  } else {
    std::printf("usage: prediction_bench coverage [F] [curves] [members] | members [F] [max_members] | "
                "size3d [F] [members] [n ...]\n");
    return 1;
  }
  return 0;
}
