// fit/fit_state.hpp — what one fit of eq. 2 carries from stage to stage, and
// its first stage: the tests it uses, their groups and scales.
//
// The stages of fit_stiffness (one unit each, see fit/stiffness_fit.hpp)
// share one FitState rather than long argument lists: the data in scaled
// units, the scatter of each group, the Ceres problems and the parameter
// blocks they share (Ceres is only forward-declared here, so the headers of
// the stages stay free of it). The set-up stage checks that the data can
// define the problem (InputError pointing at the water column otherwise) and
// computes the weights of the residuals.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "swelldem/error.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/stiffness_fit.hpp"

namespace ceres {
class LossFunction;
class Problem;
}  // namespace ceres

namespace swelldem::fit::detail {

inline constexpr double kZ95 = 1.959963984540054;
inline constexpr double kRelFloor = 1e-6;  // smallest relative scatter used as a weight (exact synthetic data)

struct Start {
  std::array<double, 3> p;  // p0 (k0 / k_scale), beta, gamma
};

// The fit's data in scaled units, whatever the mode's residuals.
struct Setup {
  double k_scale = 1.0;
  std::array<bool, 3> free{};
  std::array<double, 3> fixed_value{};  // scaled (k0 / k_scale)
  std::vector<double> gx, gy, gs;       // group x, mean/k_scale, weight scale/k_scale
};

// A refusal whose message is "problem: advice"; the model choice quotes the
// problem alone.
class Refusal : public NumericalError {
 public:
  Refusal(const std::string& problem, const std::string& advice)
      : NumericalError(problem + ": " + advice), problem_(problem) {}
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

constexpr std::size_t kLeftOut = static_cast<std::size_t>(-1);

// What one fit carries from stage to stage: the data in scaled units, the
// scatter of each group, the Ceres problems and the parameter blocks they share.
struct FitState {
  FitState(const CompressionData& d, const FitOptions& o);
  ~FitState();  // where the Ceres types are complete (fit_state.cpp)
  FitState(const FitState&) = delete;
  FitState& operator=(const FitState&) = delete;
  const CompressionData& data;
  const FitOptions& options;
  const bool robust, uniform;
  // The tests the fit uses: every test, or all but the brittle ones. groups
  // are the groups of those tests (indices into data.tests), data_group the
  // index of each in data.groups, group_of the fit group of each test.
  std::vector<CompressionGroup> groups;
  std::vector<std::size_t> data_group;
  std::vector<std::size_t> group_of;  // kLeftOut for a test the fit leaves out
  Setup s;
  std::vector<double> robust_sd;  // robust (MAD) scatter of each group, floored (N/m²)
  std::vector<double> scale_si;   // per-residual scale of each group (N/m²)
  std::unique_ptr<ceres::LossFunction> loss;  // outlives the problems, which do not own it
  std::array<double, 3> p{};      // the parameter blocks: k0 / k_scale, beta_k, gamma_k
  std::vector<double> z, tau;     // global mode: each test's random effect, each group's τ_g (N/m²)
  std::unique_ptr<ceres::Problem> problem;   // two-stage
  std::unique_ptr<ceres::Problem> gproblem;  // global (null in two-stage mode)
  std::vector<double> test_weight;           // robust weight of each test (1 without a loss)

  ceres::Problem& fitted() { return gproblem ? *gproblem : *problem; }
  double k_scale() const { return s.k_scale; }
  bool used(std::size_t test) const { return group_of[test] != kLeftOut; }
  double x_max() const { return groups.back().x; }
};

// A brittle test: a force drop on its loading branch (fit/contact.hpp), or a
// window R² below min_r2 (a break the drop rule did not see, or a curve that
// is not linear in the window).
inline bool brittle(const CompressionTest& t, double min_r2) { return t.brittle_break.found || t.r2 < min_r2; }

// The tests the fit uses. Brittle::include: all of them, in the groups as
// read. Brittle::exclude: a brittle test is left out
// and its group's statistics are those of the others.
void select_tests(FitState& f, FitResult& res);
// The stiffness scale and the fixed values in scaled units.
Setup make_setup(const std::vector<CompressionGroup>& groups, const FitOptions& options);
// InputError when nothing is free or there are fewer water contents than free parameters.
void check_determined(const FitState& f, std::size_t n_free);
// InputError when a group has too few tests for weights 1/SE².
void check_group_sizes(const FitState& f);
// The group scatter, the scaled group data and the per-residual scale of each group.
void group_scales(FitState& f);

// The whole fit for the free and fixed parameters the options give: every
// stage above and in the other units, in order (fit/stiffness_fit.cpp).
FitResult fit_model(const CompressionData& data, const FitOptions& options);

}  // namespace swelldem::fit::detail
