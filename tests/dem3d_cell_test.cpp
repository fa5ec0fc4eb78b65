// The 3D cell as a scene: the key `dimension` (written only for a 3D scene, refused with its file,
// line and column when neither 2 nor 3), the preparation in the cylinder (every sphere inside it,
// the plate loaded to F), a stored 3D packing read back to the same bits, and a whole 3D run.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/cli.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/error.hpp"
#include "swelldem/report/run_report.hpp"

namespace {
using namespace swelldem;
using namespace swelldem::dem;

// 120 spheres in a 5 mm cylinder, quasi-static driver with 8 points: a whole run in about a second.
Scene small_cell() {
  Scene s;
  s.dimension = 3;
  s.n_particles = 120;
  s.width = 5e-3;
  s.driver = Driver::quasi_static;
  s.qs_tolerance = 1e-2;
  s.curve_points = 8;
  return s;
}

TEST(Dem3dCell, DimensionKeyWrittenForThreeOnlyAndRefusedOutOfRange) {
  Scene s;
  EXPECT_EQ(to_toml(s).find("dimension"), std::string::npos);  // a 2D scene's files as before
  EXPECT_FALSE(to_json(s).contains("dimension"));
  s.dimension = 3;
  EXPECT_NE(to_toml(s).find("dimension = 3"), std::string::npos);
  EXPECT_EQ(parse_scene(to_toml(s), "round-trip").dimension, 3);
  auto through_text = [](const Scene& a) { return nlohmann::json::parse(to_json(a).dump()); };  // as a file holds it
  EXPECT_EQ(scene_from_json(through_text(s), "s.json").dimension, 3);
  EXPECT_EQ(scene_from_json(through_text(Scene{}), "s.json").dimension, 2);  // a 2D file lacks the key
  set_override(s, "dimension=2");
  EXPECT_EQ(s.dimension, 2);
  const auto path = test::scratch_dir("dem3d_cell_scene") / "scene.toml";
  std::ofstream(path) << "force = 1.0\ndimension = 4\n";
  SceneSources sources;
  const Scene bad = load_scene(path.string(), {}, &sources);
  try {
    validate(bad, sources);
    FAIL() << "dimension = 4 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 1);
    EXPECT_NE(std::string(e.what()).find("dimension = 4 must be 2"), std::string::npos) << e.what();
  }
}

TEST(Dem3dCell, PreparationFillsTheCylinderAndLoadsThePlate) {
  const Scene s = small_cell();
  const Packing p = prepare(s);
  const Particles& q = p.loaded.particles;
  ASSERT_EQ(q.dimension, 3);
  ASSERT_EQ(q.size(), 120u);
  const std::vector<double>& deposited_y = p.deposited.particles.y;  // the deposit in height order
  EXPECT_TRUE(std::is_sorted(deposited_y.begin(), deposited_y.end()));
  const double R = 0.5 * s.width;
  double top = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_LT(std::hypot(q.x[i] - R, q.z[i] - R) - R + q.r[i], 0.2 * q.r[i]) << i;  // inside, up to an overlap
    EXPECT_GT(q.y[i], 0.5 * q.r[i]);
    top = std::max(top, q.y[i] + q.r[i]);
  }
  EXPECT_NEAR(p.h0, top, 0.2 * s.d_max);  // the plate rests on the packing
  EXPECT_LT(p.h0, p.cloud_height);       // deposited below the cloud
  Engine e(engine_params(s), p.loaded);
  e.evaluate_forces();
  EXPECT_NEAR(e.plate().contact_force / s.force, 1.0, 0.02);  // equilibrium under F
  EXPECT_GT(e.measure().coordination, 2.0);  // a packing, not a gas (pairs only: the walls hold many contacts)
  EXPECT_GT(e.stats().wall_contacts, 20);                      // the cylinder and the floor carry it
}

TEST(Dem3dCell, StoredPackingSwellsToTheSameBits) {
  const Scene s = small_cell();
  const Packing p = prepare(s);
  const RunResult direct = swell(p, s, RunOptions{});
  ASSERT_TRUE(direct.complete) << direct.stop_message;
  const Packing back = parse_packing(packing_json(p), "p.json");
  EXPECT_EQ(packing_json(back), packing_json(p));
  EXPECT_EQ(back.loaded.pair_ft, p.loaded.pair_ft);
  EXPECT_EQ(back.loaded.wall_ft, p.loaded.wall_ft);
  EXPECT_EQ(report::curve_csv(swell(back, s, RunOptions{})), report::curve_csv(direct));
  // The curve swells (free swelling at 0.5 N on 120 grains: the plate rises).
  EXPECT_GT(direct.final_dh_h0, 0.05);
  // A 2D scene does not read a 3D packing's particles: its deposition keys differ (dimension).
  Scene flat = s;
  flat.dimension = 2;
  try {
    packing_for(p, flat);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dimension = 3 in the packing, 2 in the scene"), std::string::npos) << e.what();
  }
}

TEST(Dem3dCell, AParticleOutsideTheCylinderIsRefused) {
  const Scene s = small_cell();
  std::string text = packing_json(prepare(s));
  const std::string key = "\"z\":[";
  const auto at = text.find(key, text.find("\"loaded\""));
  ASSERT_NE(at, std::string::npos);
  const auto first = at + key.size();
  text.replace(first, text.find(',', first) - first, "1.0");  // particle 0 at z = 1 m
  try {
    parse_packing(text, "p.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the cylinder"), std::string::npos) << e.what();
  }
}

}  // namespace
