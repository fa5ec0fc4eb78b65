// Scene files: the shipped default holds every key with the paper's values, round trip through
// to_toml, --set overrides, refusals with file/line/column.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/error.hpp"

namespace {
using namespace swelldem;
using namespace swelldem::dem;

const std::string kDefault = std::string(SWELLDEM_SOURCE_DIR) + "/data/scenes/oedometer.toml";

TEST(DemScene, ShippedDefaultIsPaperTable1AndHasEveryKey) {
  const Scene s = load_scene(kDefault);
  EXPECT_EQ(s.n_particles, 407);
  EXPECT_EQ(s.d_min, 625e-6);
  EXPECT_EQ(s.d_max, 800e-6);
  EXPECT_EQ(s.rho, 1300);
  EXPECT_EQ(s.mu, 0.8);
  EXPECT_EQ(s.k0, 4.29e8);
  EXPECT_EQ(s.beta_k, 0.01);
  EXPECT_EQ(s.gamma_k, 12);
  EXPECT_EQ(s.x_max, 0.5);
  EXPECT_EQ(s.alpha_r, 1);
  EXPECT_EQ(s.width, 16e-3);
  EXPECT_EQ(s.gravity, 9.81);
  EXPECT_EQ(s.contact_law, ContactLaw::hertz_mindlin);
  // Every key present: the file's keys are exactly the ones to_toml writes.
  std::ifstream in(kDefault);
  int keys = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#' && line.find('=') != std::string::npos) ++keys;
  EXPECT_EQ(keys, to_json(Scene{}).size());
  // And every value equals the compiled-in default (one source of truth).
  EXPECT_EQ(to_json(s), to_json(Scene{}));
}

TEST(DemScene, RoundTripThroughToml) {
  Scene s;
  s.force = 2.5;
  s.contact_law = ContactLaw::linear;
  s.driver = Driver::quasi_static;
  s.seed = 12345678901ULL;
  s.steps = 123;
  s.dt_safety = 0.123456789012345;
  const Scene t = parse_scene(to_toml(s), "round-trip");
  EXPECT_EQ(to_json(t), to_json(s));
}

TEST(DemScene, OverridesSetAnyKey) {
  Scene s;
  set_override(s, "force=5");
  set_override(s, "n_particles = 100");
  set_override(s, "contact_law=linear");
  set_override(s, "driver=\"quasi_static\"");
  set_override(s, "k0=1e3");
  EXPECT_EQ(s.force, 5);
  EXPECT_EQ(s.n_particles, 100);
  EXPECT_EQ(s.contact_law, ContactLaw::linear);
  EXPECT_EQ(s.driver, Driver::quasi_static);
  EXPECT_THROW(set_override(s, "driver=fast"), InputError);
  EXPECT_THROW(set_override(s, "contact_law=hooke"), InputError);
  EXPECT_EQ(s.k0, 1e3);
  EXPECT_THROW(set_override(s, "forse=5"), InputError);
  EXPECT_THROW(set_override(s, "force"), InputError);
  EXPECT_THROW(set_override(s, "force=5N"), InputError);
  EXPECT_THROW(set_override(s, "n_particles=1.5"), InputError);
}

TEST(DemScene, IntegerOverrideBeyondItsTypeSaysOutOfRange) {
  Scene s;
  try {
    set_override(s, "n_particles=2147483648");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("out of range for n_particles"), std::string::npos) << what;
    EXPECT_NE(what.find("2147483647"), std::string::npos) << what;
    EXPECT_EQ(what.find("not a valid"), std::string::npos) << what;
  }
  EXPECT_THROW(set_override(s, "seed=-1"), InputError);  // no sign for an unsigned key: not an integer of its kind
}

TEST(DemScene, UnknownKeyRefusedWithItsLine) {
  try {
    parse_scene("force = 1.0\n# comment\nfrcition = 0.3\n", "scene.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "scene.toml");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().column, 1);
    EXPECT_NE(std::string(e.what()).find("frcition"), std::string::npos);
  }
}

TEST(DemScene, WrongTypeAndSyntaxRefusedWithTheirLine) {
  try {
    parse_scene("force = 1.0\nn_particles = \"many\"\n", "scene.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_NE(std::string(e.what()).find("integer"), std::string::npos);
  }
  try {
    parse_scene("force = 1.0\nmu = = 2\n", "scene.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
  }
  EXPECT_THROW(parse_scene("[particles]\nn = 3\n", "scene.toml"), InputError);  // no sections
  EXPECT_THROW(load_scene("/nonexistent/scene.toml"), InputError);
}

// A folder is refused by name, not read as an empty scene (which would run on the defaults).
TEST(DemScene, AFolderAsTheSceneFileIsRefused) {
  const auto dir = swelldem::test::scratch_dir("dem_scene_folder");
  try {
    load_scene(dir.string(), {});
    FAIL() << "a folder was read as a scene";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, dir.string());
    EXPECT_NE(std::string(e.what()).find("cannot open the scene file: it is a directory, not a file"), std::string::npos)
        << e.what();
  }
}

// validate() with the sources of load_scene: a range error points at the key's line in the file.
InputError refusal(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const auto path = swelldem::test::scratch_dir("dem_scene_sources") / "scene.toml";
  std::ofstream(path) << text;
  SceneSources sources;
  const Scene s = load_scene(path.string(), overrides, &sources);
  try {
    validate(s, sources);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return InputError("accepted");
}

TEST(DemScene, RangeErrorsNameTheFileLineAndKey) {
  const auto path = (std::filesystem::path(SWELLDEM_TEST_TMP) / "dem_scene_sources" / "scene.toml").string();
  auto e = refusal("force = 1.0\n# diameters\nd_min = -0.000625\n");
  EXPECT_EQ(e.where().file, path);
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().column_name, "d_min");
  EXPECT_NE(std::string(e.what()).find(path + ":3:1"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("d_min = -0.000625"), std::string::npos) << e.what();
  // Two keys in one refusal: the place of the first one named.
  e = refusal("d_max = 0.0008\nwidth = 0.0005\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_EQ(e.where().column_name, "width");
  // The memory bound is a range error of n_particles too.
  e = refusal("n_particles = 100000000\n");
  EXPECT_EQ(e.where().line, 1);
  // An override replaces the file's place by its own.
  e = refusal("d_min = 0.000625\n", {"d_min=-1"});
  EXPECT_EQ(e.where().file, "--set d_min=-1");
  EXPECT_NE(std::string(e.what()).find("--set d_min=-1: invalid scene"), std::string::npos) << e.what();
  // A key the file does not set (its default) has no place: none is invented.
  e = refusal("force = 1.0\n", {"n_particles=0"});
  EXPECT_EQ(e.where().file, "--set n_particles=0");
  Scene bad;
  bad.d_min = -1;
  try {
    validate(bad, {});
    FAIL();
  } catch (const InputError& err) {
    EXPECT_TRUE(err.where().file.empty()) << err.what();
  }
}

TEST(DemScene, ValidateExplainsRefusals) {
  Scene s;
  validate(s);
  s.force = 0;
  try {
    validate(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("F > 0"), std::string::npos);
  }
  s = Scene{};
  s.d_min = 1e-3;  // > d_max
  EXPECT_THROW(validate(s), InputError);
  s = Scene{};
  s.beta_k = 0;
  EXPECT_THROW(validate(s), InputError);
  s = Scene{};
  s.qs_check_every = 0;
  EXPECT_THROW(validate(s), InputError);
  s = Scene{};
  s.qs_local_damping = 1;  // Cundall's coefficient must stay below 1 (1 would stop every moving particle)
  EXPECT_THROW(validate(s), InputError);
  s.qs_local_damping = -1;  // negative: the scene's local_damping
  validate(s);
}

}  // namespace
