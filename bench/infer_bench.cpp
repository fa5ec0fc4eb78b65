// infer_bench — simulation-based calibration of `swelldem infer`'s algorithm: over synthetic cases
// drawn from the prior, how often the 95 % credible intervals hold the truth.
//
// Usage: infer_bench [--cases N] [--budget B] [--exact 1]   (defaults 30 cases, 160 model runs each)
//   The model is the two-particle stand-in (eq. 6 with a synthetic packing scatter of sd 0.004,
//   infer/forward_model.hpp), which makes the whole algorithm — compression-only posterior,
//   design box, Halton round, emulator, refinement round, MCMC — affordable in minutes for many
//   cases; the DEM itself would cost B runs per case. Each case draws (k0, beta_k, gamma_k) from
//   the prior (k0 log-uniform on [0.5, 2] in the stand-in's units, beta_k log-uniform on [1e-3, 1],
//   gamma_k uniform on [2, 30]), makes compression groups at x = 0.04 … 0.16 (10 tests, 5 % sd per
//   test) and one curve of a packing the design never uses plus noise 0.002, and runs
//   run_inference(). It prints the coverage of each parameter with its binomial standard error
//   (target 0.88–0.99), the mean held-out error and the runs per case. With --exact 1 the same
//   cases are sampled with the exact model (eq. 6 and its known scatter, no emulator, no design
//   box) by tempered SMC from the prior (infer/tempered_smc.hpp): what the likelihood does alone.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "swelldem/infer/inference.hpp"
#include "swelldem/infer/summary.hpp"
#include "swelldem/random.hpp"

namespace {

using namespace swelldem;
using namespace swelldem::infer;

struct Case {
  SofteningLaw truth{1.0, 0.1, 10.0};
  CompressionLikelihood compression;
  MeasuredCurve measured;
};

Case make_case(const ParameterSet& p, TwoParticleModel& model, int index) {
  Rng rng(1000 + static_cast<std::uint64_t>(index));
  Eigen::VectorXd z(p.dimension());
  for (int i = 0; i < p.dimension(); ++i) z[i] = rng.uniform(p.free[static_cast<std::size_t>(i)].z_lo(), p.free[static_cast<std::size_t>(i)].z_hi());
  const ParameterValues v = p.values(z);
  Case c;
  c.truth = SofteningLaw(v[0], v[1], v[2]);
  for (double x : {0.04, 0.08, 0.12, 0.16}) {
    double sum = 0, sum2 = 0;
    for (int t = 0; t < 10; ++t) {
      const double k = c.truth.stiffness(x) * (1.0 + 0.05 * rng.normal());
      sum += k;
      sum2 += k * k;
    }
    const double mean = sum / 10, sd = std::sqrt((sum2 - 10 * mean * mean) / 9);
    c.compression.x.push_back(x);
    c.compression.mean.push_back(mean);
    c.compression.se.push_back(sd / std::sqrt(10.0));
    c.compression.count.push_back(10);
  }
  const Eigen::VectorXd curve = *model.curves({{c.truth, 100000 + index, std::nullopt}})[0];
  c.measured.x = model.grid();
  for (Eigen::Index k = 0; k < curve.size(); ++k) c.measured.dh_h0.push_back(curve[k] + 0.002 * rng.normal());
  c.measured.line.assign(c.measured.x.size(), 0);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  int cases = 30, budget = 160, exact = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--cases") cases = std::atoi(argv[i + 1]);
    if (a == "--budget") budget = std::atoi(argv[i + 1]);
    if (a == "--exact") exact = std::atoi(argv[i + 1]);
  }
  ParameterSet p;
  p.free = {make_prior("k0", Scale::log_uniform, 0.5, 2.0), make_prior("beta_k", Scale::log_uniform, 1e-3, 1.0),
            make_prior("gamma_k", Scale::uniform, 2.0, 30.0)};
  p.k0 = 1.0;
  p.beta_k = 0.01;
  p.gamma_k = 12.0;
  std::vector<int> hits(3, 0);
  double held_out = 0;
  int done = 0;
  for (int k = 0; k < cases; ++k) {
    TwoParticleModel model(0.004, 0.004, 0.495, 24, 1, 1.0);
    const Case c = make_case(p, model, k);
    InferenceOptions o;
    o.budget = budget;
    o.noise_sd = 0.002;
    o.sampler.samples = 4000;
    o.sampler.seed = 7 + static_cast<std::uint64_t>(k);
    CurveInput in{c.measured, &model, 0.5, "stand-in"};
    try {
      InferenceResult r;
      if (exact != 0) {
        Posterior post{p, c.compression, {}};
        const Eigen::MatrixXd scatter = model.scatter_covariance();
        post.curves.push_back({CurveLikelihood(c.measured, model.grid(), 0.5, o.noise_sd),
                               [&model, scatter](const ParameterValues& v) {
                                 return CurvePrediction{model.mean_curve(law_of(v)), scatter};
                               }});
        SmcOptions smc;
        smc.seed = o.sampler.seed;
        r.joint = tempered_smc([&](const Eigen::VectorXd& z) { return post.log_density(z); }, p.z_lo(), p.z_hi(), smc);
        r.parameters = p;
        r.curves.resize(1);
        r.curves[0].rounds.resize(1);
        r.curves[0].rounds[0].held_out_rms = 0;
      } else {
        r = run_inference(p, c.compression, {in}, o);
      }
      const auto s = summarise(r.joint, r.parameters);
      const double truth[3] = {c.truth.k0, c.truth.beta_k, c.truth.gamma_k};
      std::string line = fmt::format("case {:2d}:", k);
      for (int i = 0; i < 3; ++i) {
        const bool in_ci = s[static_cast<std::size_t>(i)].lo <= truth[i] && truth[i] <= s[static_cast<std::size_t>(i)].hi;
        hits[static_cast<std::size_t>(i)] += in_ci ? 1 : 0;
        line += fmt::format("  {} {:.4g} in [{:.4g}, {:.4g}]{}", s[static_cast<std::size_t>(i)].name, truth[i],
                            s[static_cast<std::size_t>(i)].lo, s[static_cast<std::size_t>(i)].hi, in_ci ? "" : " MISS");
      }
      held_out += r.curves[0].rounds.back().held_out_rms;
      ++done;
      std::printf("%s  (runs %d)\n", line.c_str(), r.model_runs);
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::printf("case %2d: %s\n", k, e.what());
    }
  }
  std::printf("\nsimulation-based calibration, %d cases of %d (two-particle stand-in, budget %d):\n", done, cases, budget);
  for (int i = 0; i < 3; ++i) {
    const double cov = static_cast<double>(hits[static_cast<std::size_t>(i)]) / std::max(done, 1);
    std::printf("  %-8s coverage of the 95 %% interval %.3f +- %.3f (binomial se)\n", p.free[static_cast<std::size_t>(i)].name.c_str(),
                cov, std::sqrt(cov * (1 - cov) / std::max(done, 1)));
  }
  std::printf("  mean held-out emulator error (round 2) %.3g in dh/h0\n", held_out / std::max(done, 1));
  return 0;
}
