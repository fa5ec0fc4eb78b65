// workflow/sweep.hpp — the paper's force sensitivity study (Fig. 2), run in parallel.
//
// One DEM run per force on the same packing (same scene, same seed), spread
// over MPI ranks and threads (distribute/distribute.hpp): each run is independent and
// deterministic, so the curves do not depend on the rank or thread count.
// Under mpirun, run_sweep returns on rank 0 only (distribute::RankFinished). Each DEM curve is
// classified into the regimes of the 1D model, and the 1D model's own regime
// for the same parameters is given beside it, so a user sees where the simple
// model holds. The 1D model is placed at the same load by matching the
// initial relative contact overlap: in eqs. 4–5, p/K0 = u0/(2 r0), so the 1D
// equivalent of the DEM scene is p/K0 = δ0/d̄, with δ0 the overlap (Hertz or
// linear, the scene's law) of a contact carrying one column's share of the plate
// force: the plate's stress F / A on a column of section d̄², F d̄² / A, A the area
// the plate presses on (dem::plate_area). In the 2D layer A = W d̄ (W the box
// width, d̄ the mean diameter), the share F d̄ / W; in the 3D cylinder of diameter D
// A = π D²/4, the share 4 F d̄² / (π D²). β_K = β_k, γ_K = γ_k as the paper assumes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "swelldem/dem/scene.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/model1d.hpp"

namespace swelldem {

// n forces log-spaced from lo to hi (N), both included.
std::vector<double> log_spaced_forces(double lo, double hi, int n);

// Regime of a Δh/h0(x) curve: `compaction` if it never rises more than
// `tolerance` above 0, `dilation` if its end is within `tolerance` of its
// peak, `dilation-compaction` otherwise. The tolerance absorbs DEM noise.
Regime classify_curve(const std::vector<double>& dh_h0, double tolerance);

// The forces of a sweep, each a run of its own: two equal forces are refused (InputError naming
// both entries), as is an empty list.
void check_sweep_forces(const std::vector<double>& forces);

// p/K0 of the 1D model equivalent to the DEM scene under `force` (see above).
double equivalent_p_over_K0(const dem::Scene& scene, double force);

struct SweepRun {
  double force = 0;
  dem::RunResult result;
  std::optional<Regime> dem_regime;  // none when a guard stopped the run before its curve's first point
  Regime model1d_regime = Regime::dilation;
  double p_over_K0 = 0;  // the 1D model's equivalent load
};

struct SweepOptions {
  std::vector<double> forces;  // N
  int threads = 1;             // per rank
  distribute::Done progress;   // on rank 0, after each force (done of total), one call at a time
  double regime_tolerance = 2e-3;
};

std::vector<SweepRun> run_sweep(const dem::Scene& scene, const SweepOptions& options);

}  // namespace swelldem
