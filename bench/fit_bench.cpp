// fit_bench — time of one stiffness fit on the shipped data, and parameter error against noise level.
//
// Usage: fit_bench [--reps N] [--replicates R]
//   Part 1: median wall time of fit_stiffness() (two-stage, global; with and
//   without ceres::Covariance) over N repetitions on data/compression/synthetic_couscous.csv
//   (targets: two-stage with covariance < 0.1 ms, global < 10 ms).
//   Part 2: for noise levels scaled from the shipped design (per-test scatter
//   and force noise × s), R seeded replicates per level: RMS relative error of
//   k0 and gamma_k, mean reported SE, 95 % coverage and median time per fit; written to
//   bench/results/fit_noise.csv and plotted (error and time against noise, log-log) in
//   bench/results/fit_noise.png.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "swelldem/error.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/fit/synthetic.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/plot.hpp"

#ifndef SWELLDEM_BENCH_DIR
#define SWELLDEM_BENCH_DIR "bench"
#endif

using namespace swelldem::fit;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void time_fit(const char* label, const CompressionData& data, const FitOptions& o, int reps) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(reps));
  FitResult r;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    r = fit_stiffness(data, o);
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  std::printf("  %-36s %6d reps  median %9.1f us  (p10 %9.1f, p90 %9.1f)  k0 = %.5g, gamma_k = %.5g, it = %d\n", label,
              reps, 1e6 * t[t.size() / 2], 1e6 * t[t.size() / 10], 1e6 * t[t.size() * 9 / 10], r.k0(), r.gamma_k(),
              r.solver.iterations);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 2000, replicates = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--reps") reps = std::atoi(argv[i + 1]);
    if (a == "--replicates") replicates = std::atoi(argv[i + 1]);
  }
  const std::string path = std::string(SWELLDEM_SOURCE_DIR) + "/data/compression/synthetic_couscous.csv";
  std::printf("fit_bench: %s\n\n1. one fit on the shipped data (50 tests, 1250 window points)\n", path.c_str());
  {
    std::vector<double> t;
    for (int i = 0; i < std::max(10, reps / 20); ++i) {
      const auto t0 = Clock::now();
      const auto d = read_compression_csv(path, {});
      t.push_back(seconds_since(t0));
    }
    std::printf("  %-36s median %9.1f us\n", "read CSV + per-test stiffness", 1e6 * median(t));
  }
  const CompressionData data = read_compression_csv(path, {});
  FitOptions two, two_nc, glob, glob_nc, two_h, glob_h;
  two_nc.covariance = false;
  glob.mode = glob_nc.mode = glob_h.mode = FitMode::global;
  glob_nc.covariance = false;
  two_h.loss = glob_h.loss = Loss::huber;
  time_fit("two-stage, with covariance", data, two, reps);
  time_fit("two-stage, no covariance", data, two_nc, reps);
  time_fit("two-stage huber, with covariance", data, two_h, reps);
  time_fit("global, with covariance", data, glob, std::max(20, reps / 20));
  time_fit("global, no covariance", data, glob_nc, std::max(20, reps / 20));
  time_fit("global huber, with covariance", data, glob_h, std::max(20, reps / 20));

  std::printf("\n2. parameter error against noise level (%d replicates per level; scatter cv %.2f..%.2f and "
              "force noise %.3g N times s; beta_k fixed at 0.01, no brittle tests)\n",
              replicates, SyntheticOptions{}.cv_dry, SyntheticOptions{}.cv_wet, SyntheticOptions{}.noise);
  std::printf("  %-9s %5s  %12s %12s  %12s %12s  %9s %9s  %9s %7s\n", "mode", "s", "rms err k0", "mean SE k0",
              "rms err gam", "mean SE gam", "cover k0", "cover gam", "median us", "refused");
  std::string csv = "mode,noise_scale,rms_rel_err_k0,mean_rel_se_k0,rms_rel_err_gamma_k,mean_rel_se_gamma_k,"
                    "coverage_k0,coverage_gamma_k,median_time_us,fits,refused\n";
  std::vector<std::vector<double>> rows[2];
  for (FitMode mode : {FitMode::two_stage, FitMode::global}) {
    for (double s : {0.1, 0.25, 0.5, 1.0, 2.0}) {
      double e0 = 0, e2 = 0, se0 = 0, se2 = 0;
      int c0 = 0, c2 = 0, n = 0, refused = 0;
      std::vector<double> t;
      for (int rep = 0; rep < replicates; ++rep) {
        SyntheticOptions so;
        so.breaks = 0;
        so.seed = 90000 + static_cast<std::uint64_t>(rep);
        so.cv_dry *= s;
        so.cv_wet *= s;
        so.noise *= s;
        const auto d = make_compression_data(synthesize_compression(so), {});
        FitOptions o;
        o.mode = mode;
        const auto t0 = Clock::now();
        FitResult r;
        try {
          r = fit_stiffness(d, o);
        } catch (const swelldem::NumericalError&) {
          ++refused;  // e.g. gamma_k not identified at this scatter
          continue;
        }
        t.push_back(seconds_since(t0));
        const double d0 = (r.k0() - so.k0) / so.k0, d2 = (r.gamma_k() - so.gamma_k) / so.gamma_k;
        e0 += d0 * d0;
        e2 += d2 * d2;
        se0 += r.parameters[0].se / so.k0;
        se2 += r.parameters[2].se / so.gamma_k;
        c0 += r.parameters[0].ci_low <= so.k0 && so.k0 <= r.parameters[0].ci_high;
        c2 += r.parameters[2].ci_low <= so.gamma_k && so.gamma_k <= r.parameters[2].ci_high;
        ++n;
      }
      std::printf("  %-9s %5.2f  %11.3f%% %11.3f%%  %11.3f%% %11.3f%%  %8.1f%% %8.1f%%  %9.1f %7d\n",
                  to_string(mode).c_str(), s, 100 * std::sqrt(e0 / n), 100 * se0 / n, 100 * std::sqrt(e2 / n),
                  100 * se2 / n, 100.0 * c0 / n, 100.0 * c2 / n, 1e6 * median(t), refused);
      csv += fmt::format("{},{},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{},{}\n", to_string(mode), s,
                         std::sqrt(e0 / n), se0 / n, std::sqrt(e2 / n), se2 / n, double(c0) / n, double(c2) / n,
                         1e6 * median(t), n, refused);
      rows[mode == FitMode::global].push_back({s, std::sqrt(e0 / n), std::sqrt(e2 / n), 1e6 * median(t)});
    }
  }
  const std::filesystem::path dir = std::filesystem::path(SWELLDEM_BENCH_DIR) / "results";
  std::filesystem::create_directories(dir);
  swelldem::io::write_file_atomic(dir / "fit_noise.csv", csv);
  std::printf("\nwritten %s\n", (dir / "fit_noise.csv").string().c_str());
  if (swelldem::report::gnuplot_available()) {
    std::string body = swelldem::report::datablock("two", rows[0]) + swelldem::report::datablock("glob", rows[1]);
    body +=
        "set multiplot layout 1,2\nset logscale xy\nset xrange [0.07:3]\nset grid\nset key top left\n"
        "set xlabel 'noise level s (x the shipped data set)'\nset ylabel 'RMS relative error'\n"
        "set title 'parameter error against noise'\n"
        "plot $two using 1:2 with linespoints lw 2 pt 7 title 'k0, two-stage', "
        "$two using 1:3 with linespoints lw 2 pt 5 title 'gamma_k, two-stage', "
        "$glob using 1:2 with linespoints dt 2 pt 6 title 'k0, global', "
        "$glob using 1:3 with linespoints dt 2 pt 4 title 'gamma_k, global'\n"
        "set ylabel 'median time per fit (us)'\nset title 'time per fit against noise (with covariance)'\n"
        "plot $two using 1:4 with linespoints lw 2 pt 7 title 'two-stage', "
        "$glob using 1:4 with linespoints lw 2 pt 5 title 'global'\nunset multiplot\n";
    swelldem::report::render(dir / "fit_noise.png", body, 1400, 600);
    std::printf("written %s\n", (dir / "fit_noise.png").string().c_str());
  }
  return 0;
}
