// The files of a DEM run: curve.csv, summary.json, curve.png, VTK snapshots.
#include "swelldem/report/run_report.hpp"

#include <fmt/format.h>

#include "swelldem/report/plot.hpp"
#include "swelldem/report/vtk_scene.hpp"

namespace swelldem::report {

std::string curve_csv(const dem::RunResult& r) {
  std::string s = "step,t,x,h,dh_h0,kinetic_energy,unbalanced_force,max_overlap_ratio,coordination\n";
  for (const auto& p : r.curve)
    s += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", p.step, p.t, p.x, p.h,
                     p.dh_h0, p.kinetic_energy, p.unbalanced_force, p.max_overlap_ratio, p.coordination);
  return s;
}

nlohmann::json summary_json(const dem::Scene& scene, const dem::RunResult& r) {
  nlohmann::json j;
  j["complete"] = r.complete;
  j["stop_message"] = r.complete ? nlohmann::json(nullptr) : nlohmann::json(r.stop_message);
  j["h0"] = r.h0;
  j["peak_dh_h0"] = r.peak_dh_h0;
  j["peak_x"] = r.peak_x;
  j["final_dh_h0"] = r.final_dh_h0;
  j["final_x"] = r.final_x;
  j["steps"] = r.steps;
  j["swelling_steps"] = r.swelling_steps;
  j["deposition_steps"] = r.deposition_steps;
  j["loading_steps"] = r.loading_steps;
  j["wall_s"] = r.wall_s;
  j["particle_steps_per_s"] = r.particle_steps_per_s;
  j["curve_points"] = r.curve.size();
  j["plate_mass"] = r.plate_mass;
  j["tau_steps"] = r.tau;
  j["dt_min"] = r.dt_min;
  j["dt_max"] = r.dt_max;
  j["neighbour_builds"] = r.neighbour_builds;
  j["unconverged_increments"] = r.unconverged_increments;
  j["force"] = scene.force;
  j["packing_reloaded"] = r.packing_reloaded;
  j["scene"] = dem::to_json(scene);
  return j;
}

void plot_curve(const std::filesystem::path& png, const dem::RunResult& r) {
  std::vector<std::vector<double>> rows;
  for (const auto& p : r.curve) rows.push_back({p.x, p.dh_h0});
  if (rows.empty()) rows.push_back({0.0, 0.0});
  std::string body = datablock("curve", rows);
  const double x_end = rows.back()[0] > 0 ? rows.back()[0] : 1.0;
  body += fmt::format(
      "set title {}\nset xlabel 'x'\nset ylabel '{{/Symbol D}}h/h_0'\nset grid\nset key top left\n"
      "set xrange [0:{:.10g}]\n"
      "plot $curve u 1:2 w lp pt 7 ps 0.4 lw 2 lc rgb '#1f4e9c' t 'DEM', "
      "(1+x)**(2.0/3.0)-1 w l dt 2 lc rgb '#888888' t '(1+x)^{{2/3}} - 1 (free swelling guide)'\n",
      quote(r.complete ? "DEM oedometer: {/Symbol D}h/h_0 against x"
                               : "DEM oedometer (INCOMPLETE: stopped by a guard)"),
      x_end);
  render(png, body);
}


dem::Progress run_progress(Progress& bar) {
  return [&bar](const dem::Oedometer& o, double fraction) {
    bar.update(fraction, fmt::format("{}  step {}  dt {:.3g} s  x {:.4f}", dem::to_string(o.phase), o.engine.step_count(),
                                     o.engine.dt(), o.growth.x()));
  };
}

namespace {

// The engine's particles as the writer takes them: in 3D with z, the 3D vectors and the spin
// (omega_x, omega_y, omega about z) as one vector; in 2D the spin about z as a scalar.
ParticleArrays particle_arrays(const dem::Particles& p, double x) {
  ParticleArrays a;
  a.x = p.x, a.y = p.y, a.vx = p.vx, a.vy = p.vy, a.fx = p.fx, a.fy = p.fy, a.r = p.r, a.water_content = x;
  if (p.dimension == 3) {
    a.z = p.z, a.vz = p.vz, a.fz = p.fz;
    a.scalars = {{"stiffness", p.k}};
    a.vectors = {{"omega", {p.omega_x, p.omega_y, p.omega}}};
  } else {
    a.scalars = {{"stiffness", p.k}, {"omega", p.omega}};
  }
  return a;
}

// The cell where the engine has it: the 2D layer's walls, or the 3D cylinder about its axis.
CellDimensions cell_dimensions(const dem::Engine& e, double wall_height) {
  const dem::CellGeometry g = e.cell();
  const dem::Walls& w = e.params().walls;
  return CellDimensions{.dimension = g.dimension, .width = g.width, .axis_x = g.axis_x, .axis_z = g.axis_z,
                        .base = 0.0, .plate = g.plate_y, .wall_height = wall_height,
                        .sides = g.dimension == 3 ? w.cylinder : w.left || w.right, .bottom = g.floor,
                        .has_plate = g.plate};
}

}  // namespace

VtkFrame vtk_frame(const dem::Engine& e, long step, double x, double wall_height) {
  VtkFrame f{particles_polydata(particle_arrays(e.particles(), x)), cell_polydata(cell_dimensions(e, wall_height))};
  f.particles.field_data = {{"step", 1, {static_cast<double>(step)}}, {"x", 1, {x}}, {"plate_height", 1, {e.plate().y}}};
  return f;
}

}  // namespace swelldem::report
