// fit/fit_options.hpp — what a user can ask of the stiffness fit, and the
// names the command line gives it.
//
// Kept apart from the fit itself so that the command line, the calibration
// and the reports share one spelling of every choice (mode, weights, loss,
// brittle handling, fixed parameters) and one check of its range, and need
// neither Ceres nor the fit's stages to parse or print an option.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/parameter.hpp"

namespace swelldem::fit {

enum class FitMode { two_stage, global };
enum class Weights { standard_error, uniform };  // two-stage: 1/SE² of the group means, or all equal
enum class Loss { none, huber, cauchy };
enum class Brittle { include, exclude };  // tests with window R² < min_r2: in the group means, or left out

struct FitOptions {
  FitMode mode = FitMode::two_stage;
  Weights weights = Weights::standard_error;
  Loss loss = Loss::none;
  double loss_scale = 0.0;  // in standard deviations; 0 = 1.345 (Huber) or 2.385 (Cauchy), 95 % efficiency
  // Fixed parameters (value) or free (nullopt). Default: β_k = 0.01 as in the
  // paper's Table 1, because data up to x ≈ 0.18 barely identify it.
  PerParameter<std::optional<double>> fixed = {.k0 = std::nullopt, .beta_k = 0.01, .gamma_k = std::nullopt};
  // With β_k fixed above: fit it free first and keep it free when the data
  // identify it (see fit/stiffness_fit.hpp); false: β_k stays fixed.
  bool choose_beta = true;
  double beta_level = 0.01;  // ... freed when the F test rejects the fixed value below this p-value
  Brittle brittle = Brittle::include;
  double lack_of_fit_level = 0.01;  // the lack-of-fit test rejects eq. 2 below this p-value
  bool accept_lack_of_fit = false;  // read by lack_of_fit_refused(): go on although rejected
  int starts = 3;           // at most this many starting points
  double min_r2 = 0.95;     // a test with a lower R² is flagged
  double flag_z = 3.5;      // a test whose robust z against its group exceeds this is flagged (Iglewicz–Hoaglin's 3.5)
  bool covariance = true;   // false: skip ceres::Covariance (SEs reported as NaN)
  int max_iterations = 200; // Ceres iterations allowed per solve; a solve that needs more did not converge
};

std::string to_string(FitMode m);
std::string to_string(Weights w);
std::string to_string(Loss l);
std::string to_string(Brittle b);
FitMode parse_mode(const std::string& s);    // "two-stage" | "global"
Weights parse_weights(const std::string& s); // "se" | "uniform"
Loss parse_loss(const std::string& s);       // "none" | "huber" | "cauchy"
Brittle parse_brittle(const std::string& s); // "include" | "exclude"
// "beta_k=0.01" → the parameter and its value; throws InputError naming the accepted names.
std::pair<Parameter, double> parse_fix(const std::string& s);

// Throws InputError for options outside their ranges or data with no test.
void check_options(const CompressionData& data, const FitOptions& options);

}  // namespace swelldem::fit
