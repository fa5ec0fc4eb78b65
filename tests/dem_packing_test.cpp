// Prepared packings: prepare once, swell many. A packing written to a file and read back swells to
// the same bits; a scene that differs only in loading keys loads the stored deposit again (the same
// bits as a fresh preparation); differing deposition keys are refused with the keys named; bad
// packing files are refused with the file and the place.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/simulation.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/run_report.hpp"
#include "support/cli.hpp"

namespace {
using namespace swelldem;
using namespace swelldem::dem;

// 40 particles, quasi-static driver with 10 points: a full run in a fraction of a second.
Scene small() {
  Scene s;
  s.n_particles = 40;
  s.driver = Driver::quasi_static;
  s.qs_tolerance = 1e-2;
  s.curve_points = 10;
  return s;
}

std::string curve(const RunResult& r) {
  EXPECT_TRUE(r.complete) << r.stop_message;
  return report::curve_csv(r);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(DemPacking, StoredPackingSwellsToTheSameBits) {
  const Scene s = small();
  const Packing p = prepare(s);
  const std::string direct = curve(swell(p, s, RunOptions{}));
  EXPECT_EQ(curve(run_oedometer(s, RunOptions{})), direct);  // run_oedometer = prepare + swell
  const Packing back = parse_packing(packing_json(p), "p.json");
  EXPECT_EQ(packing_json(back), packing_json(p));
  EXPECT_EQ(curve(swell(back, s, RunOptions{})), direct);
  // Through a file on disk, and swelled twice from the same value.
  const auto dir = test::scratch_dir("dem_packing_round_trip");
  io::write_file_atomic(dir / "p.json", packing_json(p));
  const Packing read = read_packing(dir / "p.json");
  EXPECT_EQ(read.source, (dir / "p.json").string());
  EXPECT_EQ(curve(swell(read, s, RunOptions{})), direct);
  EXPECT_EQ(curve(swell(read, s, RunOptions{})), direct);
}

TEST(DemPacking, SwellingKeysNeedNoNewPreparation) {
  const Scene s = small();
  const Packing p = prepare(s);
  Scene other = s;
  other.gamma_k = 20;
  other.qs_tolerance = 3e-3;
  other.x_max = 0.3;
  const RunResult r = swell(p, other, RunOptions{});
  EXPECT_FALSE(r.packing_reloaded);
  EXPECT_EQ(r.h0, p.h0);
  EXPECT_EQ(curve(r), curve(run_oedometer(other, RunOptions{})));
}

// The deposition does not read k0, F or the friction, so loading the stored deposit under new
// values is a fresh preparation deposited at the packing's stiffness: the same bits.
TEST(DemPacking, LoadingKeysLoadTheStoredDepositAgain) {
  const Scene s = small();
  const Packing p = prepare(s);
  EXPECT_EQ(p.scene.deposition_stiffness, s.k0);  // 0 = k0, stored as the value used
  Scene other = s;
  other.force = 2.0;
  other.k0 = 3.5e8;
  other.mu = 0.4;
  const RunResult reused = swell(p, other, RunOptions{});
  EXPECT_TRUE(reused.packing_reloaded);
  EXPECT_NE(reused.h0, p.h0);
  other.deposition_stiffness = s.k0;
  const RunResult fresh = run_oedometer(other, RunOptions{});
  EXPECT_FALSE(fresh.packing_reloaded);
  EXPECT_EQ(reused.h0, fresh.h0);
  EXPECT_EQ(reused.loading_steps, fresh.loading_steps);
  EXPECT_EQ(curve(reused), curve(fresh));
}

TEST(DemPacking, DifferingDepositionKeysAreRefusedByName) {
  const Scene s = small();
  Packing p = prepare(s);
  p.source = "stored.json";
  Scene other = s;
  other.seed = 2;
  other.n_particles = 41;
  try {
    swell(p, other, RunOptions{});
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(contains(m, "stored.json")) << m;
    EXPECT_TRUE(contains(m, "seed = 1 in the packing, 2 in the scene")) << m;
    EXPECT_TRUE(contains(m, "n_particles = 40 in the packing, 41 in the scene")) << m;
    EXPECT_TRUE(contains(m, "swelldem prepare")) << m;
  }
  // An explicit deposition stiffness other than the packing's changes the deposition itself.
  other = s;
  other.deposition_stiffness = 0.5 * s.k0;
  try {
    swell(p, other, RunOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "deposition_stiffness = 429000000.0 in the packing, 214500000.0 in the scene")) << e.what();
  }
}

TEST(DemPacking, BadFilesAreRefusedWithTheirPlace) {
  const std::string good = packing_json(prepare(small()));
  auto refusal = [](const std::string& text) {
    try {
      parse_packing(text, "bad.json");
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "bad.json");
      return std::string(e.what());
    }
    ADD_FAILURE() << "accepted: " << text.substr(0, 80);
    return std::string();
  };
  // A syntax error names line and column.
  const std::string cut = refusal("{\n  \"format\": \"swelldem-packing\",\n  \"version\": ");
  EXPECT_TRUE(contains(cut, "bad.json:3:")) << cut;
  EXPECT_TRUE(contains(refusal("{\"format\": \"other\"}"), "not a packing file"));
  std::string v2 = good;
  v2.replace(v2.find("\"version\":1"), 11, "\"version\":2");
  EXPECT_TRUE(contains(refusal(v2), "version 2 is not supported"));
  // One particle too few in an array, a non-finite number, a pair out of range.
  std::string shorter = good;
  const auto at = shorter.find("\"x\":[") + 5;
  shorter.erase(at, shorter.find(',', at) - at + 1);
  EXPECT_TRUE(contains(refusal(shorter), "particles.x"));
  std::string radius = good;
  const auto r = radius.find("\"r\":[") + 5;
  radius.replace(r, radius.find(',', r) - r, "-1");
  EXPECT_TRUE(contains(refusal(radius), "radius must be > 0"));
  std::string scene = good;
  scene.replace(scene.find("\"n_particles\":40"), 16, "\"n_particles\":-4");
  EXPECT_TRUE(contains(refusal(scene), "n_particles"));
  EXPECT_THROW(read_packing(std::string(SWELLDEM_TEST_TMP) + "/no/such/packing.json"), InputError);
  // Found by the reader mutation test: a number beyond a double's range was a raw
  // json.exception.out_of_range.406 without the file; now a refusal with its place.
  std::string huge = "{\n  \"format\": \"swelldem-packing\",\n  \"version\": 1e999\n}";
  const std::string overflow = refusal(huge);
  EXPECT_TRUE(contains(overflow, "bad.json:3:14: not a packing file (a number beyond the range of a double")) << overflow;
  huge = good;
  huge.replace(huge.find("\"h0\":") + 5, 0, "1e999");
  EXPECT_TRUE(contains(refusal(huge), "number overflow parsing '1e999"));
  // A scene value that validate() refuses names the file and the key, not only the value.
  std::string force = good;
  const auto f = force.find("\"force\":") + 8;
  force.replace(f, force.find_first_of(",}", f) - f, "-1.0");
  const std::string refused = refusal(force);
  EXPECT_TRUE(contains(refused, "bad.json (column 'scene.force'): invalid scene: force = -1 N")) << refused;
  // A folder as the packing file is refused as every input file is.
  const auto dir = test::scratch_dir("dem_packing_folder");
  try {
    read_packing(dir);
    ADD_FAILURE() << "a folder was read as a packing";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "cannot open the packing file: it is a directory, not a file")) << e.what();
  }
}

// swelldem prepare writes one packing per seed; simulate --packing swells one of them.
TEST(DemPacking, PrepareAndSimulateFromTheCommandLine) {
  const auto dir = test::scratch_dir("dem_packing_cli");
  const std::string sets = "--set n_particles=40 --set driver=quasi_static --set qs_tolerance=0.01 --set curve_points=10";
  const auto prep = test::run_cli("prepare --quiet --count 2 --set seed=5 " + sets + " --out " + (dir / "p").string());
  ASSERT_EQ(prep.status, 0) << prep.out;
  ASSERT_TRUE(std::filesystem::exists(dir / "p" / "packing_5.json"));
  ASSERT_TRUE(std::filesystem::exists(dir / "p" / "packing_6.json"));
  const auto a = test::run_cli("simulate --quiet --no-plot --packing " + (dir / "p" / "packing_6.json").string() +
                               " --out " + (dir / "a").string());
  ASSERT_EQ(a.status, 0) << a.out;
  const auto b = test::run_cli("simulate --quiet --no-plot " + sets + " --set seed=6 --out " + (dir / "b").string());
  ASSERT_EQ(b.status, 0) << b.out;
  auto text = [](const std::filesystem::path& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(text(dir / "a" / "curve.csv"), text(dir / "b" / "curve.csv"));
  const auto c = test::run_cli("simulate --quiet --no-plot --packing " + (dir / "p" / "packing_6.json").string() +
                               " --set seed=7 --out " + (dir / "c").string());
  EXPECT_EQ(c.status, 2) << c.out;
  EXPECT_TRUE(contains(c.out, "seed = 6 in the packing, 7 in the scene")) << c.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "c"));
}

}  // namespace
