// End-to-end test of include/swelldem/workflow/calibrate.hpp on a tiny scene: every
// promised file is written, the report refers only to files that exist, and
// a failure half-way leaves no output folder behind.
#include "swelldem/workflow/calibrate.hpp"
#include "swelldem/report/calibrate_report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "support/cli.hpp"
#include "support/files.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/error.hpp"
#include "swelldem/fit/synthetic.hpp"
#include "swelldem/io/output.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace swelldem {
namespace {

CalibrateOptions tiny_options(const fs::path& dir) {
  dem::Scene s;
  s.n_particles = 24;
  s.width = 4e-3;
  s.force = 0.2;
  io::write_file_atomic(dir / "tiny.toml", dem::to_toml(s));
  std::ofstream m(dir / "measured.csv");
  m << "time_h,dh_h0_percent\n";
  for (int i = 1; i <= 20; ++i) m << 0.5 * i << "," << 2.0 * std::sin(0.15 * i) << "\n";
  m.close();
  CalibrateOptions o = default_calibrate_options(SWELLDEM_SOURCE_DIR "/data");  // the shipped compression tests
  o.scene = (dir / "tiny.toml").string();
  o.measured = (dir / "measured.csv").string();
  o.out = (dir / "out").string();
  return o;
}

bool has_partial_sibling(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".partial") != std::string::npos) return true;
  return false;
}

std::set<std::string> files_mentioned(const std::string& md) {
  // Every file name the report mentions, in `code` or in ![](image) links.
  const std::regex ref(R"((?:`|\]\()([A-Za-z0-9_.\-]+\.(?:png|csv|json|toml|md))(?:`|\)))");
  std::set<std::string> mentioned;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), ref); it != std::sregex_iterator(); ++it)
    mentioned.insert((*it)[1]);
  return mentioned;
}

TEST(Calibrate, WritesEveryFileAndTheReportRefersOnlyToThem) {
  const auto dir = test::scratch_dir("calibrate_ok");
  CalibrateOptions o = tiny_options(dir);
  o.members = 3;
  o.threads = 2;
  CalibrationResult r;
  const auto files = report::calibrate_and_write(o, r);
  const fs::path out = o.out;
  for (const char* f : {"fit.json", "fit.png", "band.csv", "members.csv", "residuals.csv", "compare.png", "report.md",
                        "calibrate.json", "scene.toml", "fit_residuals.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& f : files) EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string md = test::read_file(out / "report.md");
  const auto mentioned = files_mentioned(md);
  EXPECT_GE(mentioned.size(), 8u);
  for (const auto& f : mentioned) EXPECT_TRUE(fs::exists(out / f)) << "report.md refers to missing " << f;
  EXPECT_NE(md.find("sha256"), std::string::npos);
  EXPECT_NE(md.find("95 %"), std::string::npos);
  EXPECT_NE(md.find("packings alone"), std::string::npos);  // the band's two sources
  EXPECT_EQ(r.prediction.band.members, 3);
  EXPECT_TRUE(r.comparison.against_mean.tau_fitted);
  EXPECT_EQ(test::read_file(out / "band.csv").substr(0, 18), "x,mean,lo,hi,sd,sd");
  const auto j = nlohmann::json::parse(test::read_file(out / "calibrate.json"));
  for (const char* k : {"members", "wall_s", "threads"}) EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"rmse", "bias", "max_abs", "inside_band", "n_points", "tau", "tau_se"})
    EXPECT_TRUE(j["compare"].contains(k)) << k;
  EXPECT_FALSE(has_partial_sibling(dir));
  // The shipped tests do not identify beta_k: the report says that the intervals and the band are
  // conditional on its fixed value, and points to infer when the measurement falls outside the band.
  ASSERT_TRUE(r.fit.beta_choice.by_data && !r.fit.beta_choice.free);
  EXPECT_NE(md.find("conditional on that value"), std::string::npos);
  EXPECT_EQ(md.find("turns the measured curve into a posterior") != std::string::npos,
            r.comparison.inside_fraction < 0.9);
}

TEST(Calibrate, ABetaFixedByTheUserIsNotCalledUninformed) {
  const auto dir = test::scratch_dir("calibrate_beta_fixed");
  CalibrateOptions o = tiny_options(dir);
  o.members = 2;
  o.plots = false;
  o.fit.choose_beta = false;  // --beta fixed: the user's choice, not the data's
  CalibrationResult r;
  report::calibrate_and_write(o, r);
  EXPECT_EQ(test::read_file(fs::path(o.out) / "report.md").find("conditional on that value"), std::string::npos);
}

TEST(Calibrate, OneMemberIsOneRunWithTheFittedParameters) {
  const auto dir = test::scratch_dir("calibrate_one");
  CalibrateOptions o = tiny_options(dir);
  o.members = 1;
  CalibrationResult r;
  report::calibrate_and_write(o, r);
  ASSERT_EQ(r.prediction.members.size(), 1u);
  const auto& m = r.prediction.members.front();
  EXPECT_EQ(m.parameters.k0, r.fit.k0());
  EXPECT_EQ(m.parameters.gamma_k, r.fit.gamma_k());
  EXPECT_EQ(r.prediction.band.factor, 0.0);  // no band
  for (const char* f : {"curve.csv", "summary.json", "curve.png", "residuals.csv", "report.md"})
    EXPECT_TRUE(fs::exists(fs::path(o.out) / f)) << f;
  EXPECT_FALSE(fs::exists(fs::path(o.out) / "band.csv"));
  for (const auto& f : files_mentioned(test::read_file(fs::path(o.out) / "report.md")))
    EXPECT_TRUE(fs::exists(fs::path(o.out) / f)) << "report.md refers to missing " << f;
}

// With --noise-sd the report says throughout that the band holds the measurement's noise, and its z
// has σ in the denominator as residuals.csv computes it; without, it says the band does not.
TEST(Calibrate, TheReportAgreesWithItselfAboutTheNoise) {
  const auto dir = test::scratch_dir("calibrate_noise");
  CalibrateOptions o = tiny_options(dir);
  o.members = 2;
  o.noise_sd = 0.01;
  CalibrationResult r;
  report::calibrate_and_write(o, r);
  const std::string md = test::read_file(fs::path(o.out) / "report.md");
  EXPECT_NE(md.find("also contains the measurement's own noise as given, sd 0.01"), std::string::npos) << md;
  EXPECT_EQ(md.find("does not contain the measurement's own noise"), std::string::npos) << md;
  EXPECT_NE(md.find("z = (measured − mean) / √(sd² (1 + 1/N) + σ²)"), std::string::npos) << md;
}

TEST(Calibrate, AFailureHalfWayLeavesNoOutputFolder) {
  const auto dir = test::scratch_dir("calibrate_fail");
  CalibrateOptions o = tiny_options(dir);
  o.force = 1e4;  // far beyond what the softened particles can carry: the DEM guards stop every member
  o.members = 2;
  CalibrationResult r;
  EXPECT_THROW(report::calibrate_and_write(o, r), NumericalError);
  EXPECT_FALSE(fs::exists(o.out));
  EXPECT_FALSE(has_partial_sibling(dir));
  // A bad measured file is refused before anything runs, again with no folder.
  std::ofstream(dir / "measured.csv") << "time_h,dh_h0_percent\n1,2\n2,oops\n";
  o.force.reset();
  try {
    report::calibrate_and_write(o, r);
    ADD_FAILURE() << "accepted a bad measured file";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("measured.csv:3:2"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out));
}

TEST(Calibrate, ALackOfFitStopsBeforeTheDemUnlessAccepted) {
  const auto dir = test::scratch_dir("calibrate_lof");
  CalibrateOptions o = tiny_options(dir);
  fit::SyntheticOptions s;  // a sigmoidal drop of k, not eq. 2
  s.x = {0.02, 0.06, 0.10, 0.14, 0.18, 0.22, 0.26, 0.30};
  s.cv_dry = s.cv_wet = 0.05;
  s.breaks = 0;
  s.stiffness = [](double x) { return 4.29e8 * (0.2 + 0.8 / (1.0 + std::exp((x - 0.15) / 0.02))); };
  o.compression = (dir / "sigmoidal.csv").string();
  io::write_file_atomic(o.compression, fit::compression_csv(fit::synthesize_compression(s), fit::CsvUnits::um_N_percent));
  o.members = 1;
  o.plots = false;
  try {
    calibrate(o);
    ADD_FAILURE() << "calibrated with a law eq. 2 does not describe";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("eq. 2 does not describe these data"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--accept-lack-of-fit"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out));
  o.fit.accept_lack_of_fit = true;
  CalibrationResult r;
  report::calibrate_and_write(o, r);
  EXPECT_TRUE(r.fit.lack_of_fit.rejected);
  const std::string md = test::read_file(fs::path(o.out) / "report.md");
  EXPECT_NE(md.find("**Lack of fit.** eq. 2 does not describe these data"), std::string::npos) << md;
  EXPECT_NE(md.find("--accept-lack-of-fit was given"), std::string::npos);
  EXPECT_NE(md.find("**β_k**, chosen by the data: "), std::string::npos);  // and how beta_k was chosen
}

// The scene is read as simulate reads it: a refused value names the file, its line and the key (or
// the option that set it), before anything runs; a folder given as the scene is refused by name.
TEST(Calibrate, SceneRefusalsNameTheFileLineAndKey) {
  const auto dir = test::scratch_dir("calibrate_scene");
  CalibrateOptions o = tiny_options(dir);
  auto refusal = [&o]() -> InputError {
    CalibrationResult r;
    try {
      report::calibrate_and_write(o, r);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "accepted";
    return InputError("accepted");
  };
  std::ofstream(o.scene) << "n_particles = 24\nwidth = 0.004\n# diameters\nd_min = -0.000625\n";
  InputError e = refusal();
  EXPECT_EQ(e.where().file, o.scene) << e.what();
  EXPECT_EQ(e.where().line, 4) << e.what();
  EXPECT_EQ(e.where().column_name, "d_min") << e.what();
  EXPECT_NE(std::string(e.what()).find(o.scene + ":4:1 (column 'd_min'): invalid scene"), std::string::npos) << e.what();
  // An override is named as such; the force of --force by the option.
  std::ofstream(o.scene) << "n_particles = 24\nwidth = 0.004\n";
  o.overrides = {"d_max=0.0001"};
  EXPECT_EQ(refusal().where().file, "--set d_max=0.0001");
  o.overrides.clear();
  o.force = -1.0;
  EXPECT_EQ(refusal().where().file, "--force");
  o.force.reset();
  o.scene = dir.string();
  EXPECT_NE(std::string(refusal().what()).find(dir.string() + ": cannot open the scene file: it is a directory"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(o.out));
}

TEST(Calibrate, StressIsConvertedWithLayerThickness) {
  dem::Scene s;
  // F = p W d_mean: 10 kPa * 16 mm * 712.5 um = 0.114 N
  EXPECT_NEAR(force_from_stress(s, 10e3), 10e3 * 16e-3 * 712.5e-6, 1e-15);
}

// The options of one group of a --help text, e.g. "Fit of eq. 2".
std::set<std::string> options_of_group(const std::string& help, const std::string& group) {
  std::set<std::string> names;
  const auto at = help.find("\n" + group + ":\n");
  if (at == std::string::npos) return names;
  std::istringstream in(help.substr(at + group.size() + 3));
  for (std::string line; std::getline(in, line) && !line.empty();) {
    const auto dash = line.find_first_not_of(' ');
    if (dash != std::string::npos && line.compare(dash, 2, "--") == 0)
      names.insert(line.substr(dash, line.find_first_of(" ,", dash) - dash));
  }
  return names;
}

TEST(CliCalibrate, TakesTheFitOptionsOfFit) {
  const auto c = test::run_cli("calibrate --help"), f = test::run_cli("fit --help");
  const auto in_calibrate = options_of_group(c.out, "Fit of eq. 2"), in_fit = options_of_group(f.out, "Fit of eq. 2");
  EXPECT_GE(in_fit.size(), 12u);
  EXPECT_EQ(in_calibrate, in_fit);
  for (const char* opt : {"--beta", "--fix", "--free", "--accept-lack-of-fit", "--brittle", "--mode", "--loss"})
    EXPECT_EQ(in_fit.count(opt), 1u) << opt;
  EXPECT_EQ(c.out.find("--free-beta"), std::string::npos);
}

TEST(CliCalibrate, HelpListsTheMainOptions) {
  const auto r = test::run_cli("calibrate --help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--compression", "--measured", "--config", "--force", "--stress-kpa", "--members", "--driver",
                          "--packings", "--threads", "--out"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

const std::string kLabExport = SWELLDEM_SOURCE_DIR "/data/compression/lab_export/";
// The smallest ensemble the CLI tests run: 2 members of 24 particles, no plots (well under a second).
const std::string kTinyCalibrate =
    "calibrate --quiet --no-plot --members 2 --threads 2 --force 0.2 --tau-h 5 --set n_particles=24 --set width=4e-3";

// The shipped manifest with every test file named by its path in data/, but the file of test `id`,
// named `file` (a path relative to wherever the manifest is written).
std::string shipped_manifest_but(const std::string& id, const std::string& file) {
  std::istringstream in(test::read_file(kLabExport + "manifest.csv"));
  std::string out, line;
  std::getline(in, line);
  out += line + "\n";  // the names row: test_id,w_percent,diameter_um,file
  while (std::getline(in, line)) {
    const auto comma = line.rfind(',');
    const bool that_test = line.rfind(id + ",", 0) == 0;
    out += line.substr(0, comma + 1) + (that_test ? file : kLabExport + line.substr(comma + 1)) + "\n";
  }
  return out;
}

// A lab-export test file (time, extension, load) with every load doubled. Doubling is exact in
// binary, and so is the stiffness k = sum(F d) / sum(d^2) / (2 r) made from the doubled loads.
std::string loads_doubled(const std::string& text) {
  std::istringstream in(text);
  std::ostringstream out;
  out.precision(17);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] < '0' || line[0] > '9') {
      out << line << "\n";  // metadata, names and units rows
      continue;
    }
    const auto comma = line.rfind(',');
    out << line.substr(0, comma + 1) << 2.0 * std::stod(line.substr(comma + 1)) << "\n";
  }
  return out.str();
}

// calibrate reads the test files a manifest names, relative to the manifest: one test's file there
// holds twice the shipped loads, and that test alone comes out twice as stiff as with the shipped files.
TEST(CliCalibrate, ReadsTheTestFilesItsManifestNames) {
  const auto dir = test::scratch_dir("cli_calibrate_manifest");
  fs::create_directories(dir / "lab");
  std::ofstream(dir / "lab" / "w4.05_01.csv") << loads_doubled(test::read_file(kLabExport + "w4.05_01.csv"));
  std::ofstream(dir / "manifest.csv") << shipped_manifest_but("w4.05_01", "lab/w4.05_01.csv");
  const auto shipped = test::run_cli("fit --no-plot " + kLabExport + "manifest.csv --out " + (dir / "shipped").string());
  ASSERT_EQ(shipped.status, 0) << shipped.out;
  const auto r = test::run_cli(kTinyCalibrate + " --compression " + (dir / "manifest.csv").string() + " --out " +
                               (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto cal = nlohmann::json::parse(test::read_file(dir / "out" / "calibrate.json"));
  EXPECT_EQ(cal["inputs"]["compression"]["file"], (dir / "manifest.csv").string());
  const auto fit = nlohmann::json::parse(test::read_file(dir / "out" / "fit.json"));
  const auto ref = nlohmann::json::parse(test::read_file(dir / "shipped" / "fit.json"));
  EXPECT_EQ(fit["input"]["columns"]["displacement"], "displacement_mm");  // the test files' "Extension", "(mm)"
  ASSERT_EQ(fit["tests"].size(), 50u);
  ASSERT_EQ(ref["tests"].size(), 50u);
  for (std::size_t i = 0; i < 50; ++i) {
    const auto &a = fit["tests"][i], &b = ref["tests"][i];
    ASSERT_EQ(a["id"], b["id"]);
    const double factor = a["id"] == "w4.05_01" ? 2.0 : 1.0;
    EXPECT_EQ(a["k"].get<double>(), factor * b["k"].get<double>()) << a["id"];
  }
}

// calibrate.json and report.md name every test file the manifest names, as resolved, with the sha256
// of its bytes (fit.json too); one test file changed behind the unchanged manifest changes its entry
// alone. Here that test's file is a copy of the shipped one beside the manifest, then its loads doubled.
TEST(CliCalibrate, RecordsEveryTestFileItsManifestNamesWithItsSha256) {
  const auto dir = test::scratch_dir("cli_calibrate_manifest_sha256");
  fs::create_directories(dir / "lab");
  const fs::path own = dir / "lab" / "w4.05_01.csv";
  fs::copy_file(kLabExport + "w4.05_01.csv", own);
  std::ofstream(dir / "manifest.csv") << shipped_manifest_but("w4.05_01", "lab/w4.05_01.csv");
  auto calibrate = [&](const std::string& out) {
    const auto r = test::run_cli(kTinyCalibrate + " --compression " + (dir / "manifest.csv").string() + " --out " +
                                 (dir / out).string());
    EXPECT_EQ(r.status, 0) << r.out;
    return nlohmann::json::parse(test::read_file(dir / out / "calibrate.json"))["inputs"]["compression"];
  };
  const auto before = calibrate("a");
  EXPECT_EQ(before["sha256"], io::sha256_file(dir / "manifest.csv"));
  const auto& files = before["test_files"];
  ASSERT_EQ(files.size(), 50u);
  EXPECT_EQ(files[0], nlohmann::json({{"test_id", "w4.05_01"}, {"file", own.string()},
                                      {"sha256", io::sha256_file(kLabExport + "w4.05_01.csv")}}));
  const std::string md = test::read_file(dir / "a" / "report.md");
  std::istringstream manifest(test::read_file(kLabExport + "manifest.csv"));
  std::string row;
  std::getline(manifest, row);  // names row
  for (std::size_t i = 0; std::getline(manifest, row); ++i) {
    ASSERT_LT(i, files.size());
    const std::string id = row.substr(0, row.find(','));
    const std::string file = i == 0 ? own.string() : kLabExport + row.substr(row.rfind(',') + 1);
    EXPECT_EQ(files[i]["test_id"], id);
    EXPECT_EQ(files[i]["file"], file);
    EXPECT_EQ(files[i]["sha256"], io::sha256_file(file)) << id;
    EXPECT_NE(md.find("| compression test " + id + " | `" + file + "` | `" + io::sha256_file(file) + "` |"),
              std::string::npos)
        << id;
  }
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir / "a" / "fit.json"))["input"]["test_files"], files);

  std::ofstream(own, std::ios::trunc) << loads_doubled(test::read_file(kLabExport + "w4.05_01.csv"));
  const auto after = calibrate("b");
  EXPECT_EQ(after["sha256"], before["sha256"]);
  ASSERT_EQ(after["test_files"].size(), 50u);
  auto changed = files[0];
  changed["sha256"] = io::sha256_file(own);
  EXPECT_NE(changed["sha256"], files[0]["sha256"]);
  EXPECT_EQ(after["test_files"][0], changed);
  for (std::size_t i = 1; i < 50; ++i) EXPECT_EQ(after["test_files"][i], files[i]) << i;
}

// A manifest row whose file is missing: exit 2 naming the manifest's line and column and the file,
// before anything runs, and no output folder.
TEST(CliCalibrate, RefusesAManifestRowWhoseFileIsMissing) {
  const auto dir = test::scratch_dir("cli_calibrate_manifest_missing");
  std::ofstream(dir / "manifest.csv") << shipped_manifest_but("w4.05_02", "lab/nothere.csv");
  const auto r = test::run_cli(kTinyCalibrate + " --compression " + (dir / "manifest.csv").string() + " --out " +
                               (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.out;
  // w4.05_02 is the second test: line 3 of the manifest; the file is its 4th column.
  EXPECT_NE(r.out.find((dir / "manifest.csv").string() + ":3:4 (column 'file')"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'lab/nothere.csv'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace swelldem

namespace swelldem {
namespace {

// A logger file as the measured curve: 4 readings under load before the swelling start, then the
// swelling, in minutes and mm. They are carried to the band figure, and left out of the comparison.
TEST(Calibrate, ALoggersReadingsBeforeT0ReachTheBandFigureAndNotTheComparison) {
  const auto dir = test::scratch_dir("calibrate_logger");
  CalibrateOptions o = tiny_options(dir);
  {
    std::ofstream m(dir / "logger.csv");
    m << "Logger;cell 2\nTime (min);Height (mm)\n";
    for (int i = 0; i < 4; ++i) m << 15 * i << ";" << fmt::format("{:.4f}", 20.004 - 0.001 * i) << "\n";
    for (int i = 0; i <= 20; ++i)
      m << 60 + 30 * i << ";" << fmt::format("{:.6f}", 20.0 * (1.0 + 0.02 * std::sin(0.15 * i))) << "\n";
  }
  o.measured = (dir / "logger.csv").string();
  o.measured_logger.t0 = 3600.0;
  o.members = 2;
  o.threads = 2;
  CalibrationResult r;
  report::calibrate_and_write(o, r);
  EXPECT_EQ(r.comparison.against_mean.before_time.size(), 4u);
  EXPECT_EQ(r.comparison.points.size(), 21u);  // the readings from t0 on, and only they
  EXPECT_EQ(r.comparison.against_mean.before_time.front(), -3600.0);
  EXPECT_TRUE(test::is_whole_png(fs::path(o.out) / "compare.png"));
}

}  // namespace
}  // namespace swelldem
