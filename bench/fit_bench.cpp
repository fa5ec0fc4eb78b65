// fit_bench — time of one stiffness fit on the shipped data, and parameter error against noise level;
// with `decisions`, how often the fit's own decisions are right.
//
// Usage: fit_bench [--reps N] [--replicates R]
//        fit_bench decisions [--replicates R]    (default R = 1000 per row)
//   Part 1: median wall time of fit_stiffness() (two-stage, global; with and
//   without ceres::Covariance) over N repetitions on data/compression/synthetic_couscous.csv
//   (targets: two-stage with covariance < 0.1 ms, global < 10 ms).
//   Part 2: for noise levels scaled from the shipped design (per-test scatter
//   and force noise × s), R seeded replicates per level: RMS relative error of
//   k0 and gamma_k, mean reported SE, 95 % coverage and median time per fit; written to
//   bench/results/fit_noise.csv and plotted (error and time against noise, log-log) in
//   bench/results/fit_noise.png.
//   decisions: on R seeded synthetic data sets per row, (a) the rejection rate
//   of the lack-of-fit test on correct eq. 2 data (shipped narrow design and
//   the wide design of data/compression/synthetic_wide_range.csv, no brittle
//   tests) at its level 0.01 and at 0.05, how often beta_k is freed and the
//   95 % coverage of each parameter under the default model choice; (b) its
//   power on a sigmoidal law; (c) what brittle tests do to the fit, kept in
//   the group means (the default) or left out.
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

// ---- decisions --------------------------------------------------------------

SyntheticOptions narrow_design(std::uint64_t seed) {
  SyntheticOptions s;  // the shipped data's design: x <= 0.181, beta_k = 0.01, gamma_k = 12
  s.breaks = 0;
  s.seed = seed;
  return s;
}

SyntheticOptions wide_design(std::uint64_t seed) {
  SyntheticOptions s = narrow_design(seed);  // data/compression/synthetic_wide_range.csv's design
  s.x = {0.01, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45};
  s.beta_k = 0.3;
  s.gamma_k = 15.0;
  return s;
}

struct Tally {
  int n = 0, refused = 0, reject01 = 0, reject05 = 0, freed = 0;
  long tests = 0, outliers = 0;  // tests, and tests flagged as outliers against their group
  PerParameter<int> cover{}, free_n{};
  PerParameter<double> err{};  // sum of relative errors (bias)
  PerParameter<double> err2{};
  void add(const FitResult& r, const SyntheticOptions& s) {
    const PerParameter<double> truth = {.k0 = s.k0, .beta_k = s.beta_k, .gamma_k = s.gamma_k};
    ++n;
    reject01 += r.lack_of_fit.rejected;
    reject05 += r.lack_of_fit.tested && r.lack_of_fit.p_value < 0.05;
    freed += r.beta_choice.free;
    for (const auto& t : r.tests) {
      ++tests;
      outliers += std::abs(t.z) > r.options.flag_z;
    }
    for (Parameter p : kParameters) {
      const auto& e = r.parameters[p];
      const double d = e.value / truth[p] - 1.0;
      err[p] += d;
      err2[p] += d * d;
      if (e.fixed) continue;
      ++free_n[p];
      cover[p] += e.ci_low <= truth[p] && truth[p] <= e.ci_high;
    }
  }
  std::string coverage(Parameter p) const {
    return free_n[p] == 0 ? std::string("     -") : fmt::format("{:5.1f}%", 100.0 * cover[p] / free_n[p]);
  }
};

// Fits R replicates of a design; a refused fit (NumericalError) is counted, not fitted.
template <typename Design>
Tally run_design(Design design, std::uint64_t seed0, int replicates, const FitOptions& o, int breaks = 0) {
  Tally t;
  for (int rep = 0; rep < replicates; ++rep) {
    SyntheticOptions s = design(seed0 + static_cast<std::uint64_t>(rep));
    s.breaks = breaks;
    const auto data = make_compression_data(synthesize_compression(s), {});
    try {
      t.add(fit_stiffness(data, o), s);
    } catch (const swelldem::NumericalError&) {
      ++t.refused;
    }
  }
  return t;
}

void print_rates(const char* label, const Tally& t) {
  const double p = double(t.reject01) / t.n;
  std::printf("  %-38s %5d %7d  %6.2f%% +- %4.2f  %6.2f%%  %6.1f%%   %s %s %s  %6.2f%%\n", label, t.n, t.refused,
              100 * p, 100 * std::sqrt(p * (1 - p) / t.n), 100.0 * t.reject05 / t.n, 100.0 * t.freed / t.n,
              t.coverage(Parameter::k0).c_str(), t.coverage(Parameter::beta_k).c_str(),
              t.coverage(Parameter::gamma_k).c_str(), 100.0 * t.outliers / t.tests);
}

void bench_decisions(int replicates) {
  std::printf("fit_bench decisions: %d seeded replicates per row\n\n", replicates);
  std::printf("a. correct eq. 2 data, no brittle tests: lack-of-fit rejections (level 0.01, and at 0.05),\n"
              "   beta_k freed by the default model choice, 95 %% coverage of k0, beta_k, gamma_k when fitted,\n"
              "   share of the (clean) tests flagged as outliers against their group\n");
  std::printf("  %-38s %5s %7s  %15s  %7s  %7s   %6s %6s %6s  %7s\n", "design / fit", "fits", "refused",
              "reject at 0.01", "at 0.05", "freed", "k0", "beta", "gamma", "outlier");
  FitOptions two, glob, hub, uni;
  glob.mode = FitMode::global;
  hub.loss = Loss::huber;
  uni.weights = Weights::uniform;
  for (const auto& [label, o] : {std::pair{"two-stage", two}, std::pair{"global", glob},
                                 std::pair{"two-stage huber", hub}, std::pair{"two-stage uniform", uni}}) {
    print_rates(fmt::format("narrow x <= 0.18, {}", label).c_str(), run_design(narrow_design, 300000, replicates, o));
    print_rates(fmt::format("wide x <= 0.45, {}", label).c_str(), run_design(wide_design, 400000, replicates, o));
  }
  std::printf("\n   the model choice on the wide design with other true beta_k (two-stage)\n");
  for (const double beta : {0.01, 0.05, 0.1, 0.2}) {
    auto design = [beta](std::uint64_t seed) {
      SyntheticOptions s = wide_design(seed);
      s.beta_k = beta;
      return s;
    };
    print_rates(fmt::format("wide x <= 0.45, true beta_k {:g}", beta).c_str(),
                run_design(design, 450000, replicates, two));
  }
  std::printf("\nb. power: a sigmoidal law k0 [0.2 + 0.8 / (1 + exp((x - 0.15)/0.02))] at 8 water contents 2-30 %%\n");
  for (const double cv : {0.05, 0.15}) {
    auto sigmoid = [cv](std::uint64_t seed) {
      SyntheticOptions s = narrow_design(seed);
      s.x = {0.02, 0.06, 0.10, 0.14, 0.18, 0.22, 0.26, 0.30};
      s.cv_dry = s.cv_wet = cv;
      s.stiffness = [](double x) { return 4.29e8 * (0.2 + 0.8 / (1.0 + std::exp((x - 0.15) / 0.02))); };
      return s;
    };
    print_rates(fmt::format("sigmoid, per-test scatter cv {:.2f}", cv).c_str(),
                run_design(sigmoid, 500000, replicates, two));
  }
  std::printf("\nc. brittle tests (shipped design, beta_k fixed at 0.01): kept in the group means or left out\n");
  std::printf("  %-30s %5s %7s  %9s %9s  %9s %9s  %8s %8s  %8s\n", "brittle tests", "fits", "refused", "bias k0",
              "rms k0", "bias gam", "rms gam", "cover k0", "cover g", "LOF 0.01");
  for (int breaks : {0, 3, 6})
    for (Brittle b : {Brittle::include, Brittle::exclude}) {
      if (breaks == 0 && b == Brittle::exclude) continue;
      FitOptions o;
      o.choose_beta = false;
      o.brittle = b;
      const Tally t = run_design(narrow_design, 600000, replicates, o, breaks);
      std::printf("  %-30s %5d %7d  %8.2f%% %8.2f%%  %8.2f%% %8.2f%%  %7.1f%% %7.1f%%  %7.2f%%\n",
                  fmt::format("{} of 50, {}", breaks, to_string(b)).c_str(), t.n, t.refused, 100 * t.err.k0 / t.n,
                  100 * std::sqrt(t.err2.k0 / t.n), 100 * t.err.gamma_k / t.n, 100 * std::sqrt(t.err2.gamma_k / t.n),
                  100.0 * t.cover.k0 / t.n, 100.0 * t.cover.gamma_k / t.n, 100.0 * t.reject01 / t.n);
    }
}

}  // namespace

// Part 1: median wall time of one fit on the shipped data.
void bench_timing(int reps) {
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
  for (FitOptions* o : {&two, &two_nc, &glob, &glob_nc, &two_h, &glob_h}) o->choose_beta = false;  // as given
  two_nc.covariance = false;
  glob.mode = glob_nc.mode = glob_h.mode = FitMode::global;
  glob_nc.covariance = false;
  two_h.loss = glob_h.loss = Loss::huber;
  time_fit("two-stage, with covariance", data, two, reps);
  time_fit("two-stage, no covariance", data, two_nc, reps);
  time_fit("two-stage huber, with covariance", data, two_h, reps);
  time_fit("two-stage, beta_k chosen (default)", data, FitOptions{}, reps);
  time_fit("global, with covariance", data, glob, std::max(20, reps / 20));
  time_fit("global, no covariance", data, glob_nc, std::max(20, reps / 20));
  time_fit("global huber, with covariance", data, glob_h, std::max(20, reps / 20));

}

// Part 2: parameter error, reported SE, coverage and time against the noise level.
void bench_noise(int replicates) {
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
        o.choose_beta = false;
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
        se0 += r.parameters.k0.se / so.k0;
        se2 += r.parameters.gamma_k.se / so.gamma_k;
        c0 += r.parameters.k0.ci_low <= so.k0 && so.k0 <= r.parameters.k0.ci_high;
        c2 += r.parameters.gamma_k.ci_low <= so.gamma_k && so.gamma_k <= r.parameters.gamma_k.ci_high;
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
}

int main(int argc, char** argv) {
  int reps = 2000, replicates = 200;
  const bool decisions = argc > 1 && std::string(argv[1]) == "decisions";
  if (decisions) replicates = 1000;
  for (int i = decisions ? 2 : 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--reps") reps = std::atoi(argv[i + 1]);
    if (a == "--replicates") replicates = std::atoi(argv[i + 1]);
  }
  if (decisions) {
    bench_decisions(replicates);
    return 0;
  }
  bench_timing(reps);
  bench_noise(replicates);
  return 0;
}
