// report/run_report.hpp — how a DEM run leaves the program: curve.csv, summary.json, curve.png,
// VTK snapshots (the engine's state as the parts of report/vtk_scene.hpp).
//
// The DEM layer returns typed results (dem::RunResult, dem::Engine states);
// every file a run writes is made here, so dem/ knows nothing of formats.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "swelldem/dem/engine.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/report/progress.hpp"
#include "swelldem/report/vtk_polydata.hpp"

namespace swelldem::report {

// Header: step,t,x,h,dh_h0,kinetic_energy,unbalanced_force,max_overlap_ratio,coordination (full precision).
std::string curve_csv(const dem::RunResult& r);
nlohmann::json summary_json(const dem::Scene& scene, const dem::RunResult& r);
void plot_curve(const std::filesystem::path& png, const dem::RunResult& r);

// A run's progress hook that shows the phase, step, time step and x on `bar`.
dem::Progress run_progress(Progress& bar);

// One snapshot of the engine: its particles (point data radius, diameter, velocity, force, x,
// stiffness, omega; in 3D with z, and force and omega as 3-vectors; field data step, x,
// plate_height) and its cell where the engine has it (engine.cell()), with side walls drawn
// `wall_height` high (m).
struct VtkFrame {
  PolyData particles, cell;
};
VtkFrame vtk_frame(const dem::Engine& engine, long step, double x, double wall_height);

}  // namespace swelldem::report
