// report/sweep_report.hpp — how a force sweep leaves the program: sweep.csv, sweep.json and
// sweep.png (the paper's Fig. 2: Δh/h0 against normalised step and against x, one line per force).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swelldem/io/output.hpp"
#include "swelldem/workflow/sweep.hpp"

namespace swelldem::report {

// Columns: force_N, peak_dh_h0, peak_x, final_dh_h0, regime, model1d_regime, p_over_K0, h0_m, complete
std::string sweep_csv(const std::vector<SweepRun>& runs);
// One line per run a stability guard stopped ("run I (F = F N) stopped: CAUSE"), empty when none was;
// written as INCOMPLETE by write_sweep.
std::string stopped_runs(const std::vector<SweepRun>& runs);
// The DEM regime of a run's curve, "none" when a guard stopped it before its first point.
std::string dem_regime_name(const SweepRun& run);
// The curve file of each run: curve_F<force>N.csv with the force to 4 significant digits, or to
// as many as tell it apart when two forces share those 4 (0.1 and 0.1000000001): never one file for two runs.
std::vector<std::string> sweep_curve_names(const std::vector<SweepRun>& runs);
nlohmann::json sweep_json(const std::vector<SweepRun>& runs);
// Two panels like the paper's Fig. 2: Δh/h0 against normalised step, and against x.
void plot_sweep(const std::filesystem::path& out, const std::vector<SweepRun>& runs);
// Every file of a sweep into `out` (not committed): curve_F<force>N.csv per force, sweep.csv,
// sweep.json (the summary with the scene) and, with `plot`, sweep.png. Returns the summary as
// `sweep --json` prints it (without the scene).
nlohmann::json write_sweep(const io::OutputDir& out, const dem::Scene& scene, const std::vector<SweepRun>& runs,
                           int ranks, int threads, bool plot);

}  // namespace swelldem::report
