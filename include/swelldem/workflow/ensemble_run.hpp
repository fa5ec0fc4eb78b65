// workflow/ensemble_run.hpp — the ensemble prediction of an oedometer curve: many packings, many parameter
// draws, in parallel, the same bits for any thread count.
//
// Member i swells its own packing (seed = scene seed + i, or the i-th stored packing) with its own
// draw of (k0, beta_k, gamma_k) from the fit's covariance: the members' spread is the predictive
// spread for one lab sample (predictive_band.hpp). Each packing is deposited once — at the scene's own
// stiffness, so the deposit does not depend on the draw — then loaded under the member's k0, and
// with split_sources also under the fitted k0 and swelled with the fitted parameters: those runs
// alone give the packing scatter, and what the full spread adds is the parameter uncertainty.
// A member stopped by a stability guard is left out and listed with its index and cause.
// Members are keyed by their index (draws are made before any run, on rank 0, and shared), so the
// result does not depend on which rank or thread ran which member. The members are spread over
// MPI ranks and threads (distribute/distribute.hpp); under mpirun, predict_ensemble returns on rank 0 only.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/material.hpp"
#include "swelldem/workflow/parameter_draws.hpp"
#include "swelldem/workflow/predictive_band.hpp"

namespace swelldem {

struct EnsembleOptions {
  int members = 32;
  std::uint64_t draw_seed = 2024;   // seed of the parameter draws
  bool split_sources = true;        // also swell every packing with the fitted parameters
  int threads = 1;                  // per rank
  const std::vector<dem::Packing>* packings = nullptr;  // stored packings, one per member (none: prepared)
  distribute::Done progress;        // on rank 0, after each member (done of total), one call at a time
  // Inside each member's preparation and runs, now and then, on the thread running it; a caller
  // abandons the ensemble by throwing from it (the exception leaves predict_ensemble).
  dem::Progress run_progress;
};

struct EnsembleMember {
  int index = 0;
  std::uint64_t packing_seed = 0;
  SofteningLaw parameters{1.0, 1.0, 0.0};               // k0, beta_k, gamma_k of this member (eq. 2)
  dem::RunResult run;                                    // the member: its packing and its parameters
  std::optional<dem::RunResult> at_fit;                  // its packing with the fitted parameters
  bool complete() const { return run.complete && (!at_fit || at_fit->complete); }
  std::string stop_message() const { return !run.complete ? run.stop_message : at_fit ? at_fit->stop_message : ""; }
};

struct EnsemblePrediction {
  std::vector<EnsembleMember> members;     // every member, in index order (stopped ones included)
  std::vector<int> stopped;                // indices of the members left out
  PredictiveBand band;                     // of the complete members
  std::optional<PredictiveBand> packing_band;  // the same packings at the fitted parameters
  std::vector<double> parameter_sd;        // sqrt(max(0, sd² − sd_packing²)) on band.x (with split_sources)
};

// `scene` is the scene as given (its k0 is the deposition stiffness when it leaves that key at 0);
// `fitted` and `covariance` are the fit's (k0, beta_k, gamma_k). With one member there is no draw:
// it is one run with the fitted parameters. Throws NumericalError when fewer than two members
// (one, for a single-member ensemble) complete.
EnsemblePrediction predict_ensemble(const dem::Scene& scene, const SofteningLaw& fitted,
                                    const Eigen::Matrix3d& covariance, const EnsembleOptions& options);

}  // namespace swelldem
