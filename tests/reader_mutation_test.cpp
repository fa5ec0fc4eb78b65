// Mutation test of every reader of user files: seeded byte flips, random
// bytes, truncations, deleted ranges and inserted NUL, CR, quotes,
// separators, number fragments, UTF-8 and latin-1 bytes over the shipped
// files. Every case must end in a result or a clean refusal (an InputError
// naming the file); through the command line, in exit 0 with its output, or
// exit 2 (input) or 3 (numerical) with a message naming the file and no output
// folder left behind. Never a crash, another exception, or a raw exception text.
//
// Run time (a reason for a test above 2 s): about 3 s for the 12 000
// in-process cases, about 8 s for the 250 command-line cases, which are
// process start-ups. ctest runs the two as separate tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/mutation.hpp"
#include "swelldem/compare/compare.hpp"
#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/preparation.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/error.hpp"
#include "swelldem/fit/compression.hpp"

namespace swelldem::test {
namespace {

const std::string kData = SWELLDEM_SOURCE_DIR "/data/";
constexpr std::uint64_t kSeed = 20240611;

fit::CompressionOptions german_columns() {
  fit::CompressionOptions o;
  for (const char* m : {"test_id=Probe", "w_percent=Wassergehalt", "diameter=Durchmesser", "displacement=Weg",
                        "force=Kraft"})
    o.input.columns.push_back(io::parse_column_mapping(m));
  return o;
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// A five-test manifest (one test per water content) beside copies of its test
// files, so that one test file can be replaced by its mutation.
std::filesystem::path small_manifest(const std::filesystem::path& dir) {
  const auto src = std::filesystem::path(kData) / "compression/lab_export";
  std::string manifest = "test_id,w_percent,diameter_um,file\n";
  std::ifstream in(src / "manifest.csv");
  std::string line;
  std::getline(in, line);
  for (int n = 0; std::getline(in, line); ++n) {
    if (n % 10 != 5) continue;  // w*_06: the brittle test w7.89_06 is among them
    manifest += line + "\n";
    const std::string file = line.substr(line.rfind(',') + 1);
    std::filesystem::copy_file(src / file, dir / file, std::filesystem::copy_options::overwrite_existing);
  }
  write_bytes(dir / "manifest.csv", manifest);
  return dir / "manifest.csv";
}

// A packing of six particles (swelldem prepare's file), prepared here: a packing
// file holds every scene key, so a shipped one would go stale with the scene.
std::filesystem::path small_packing(const std::filesystem::path& dir) {
  dem::Scene s;
  s.n_particles = 6;
  const auto p = dir / "packing_1.json";
  write_bytes(p, dem::packing_json(dem::prepare(s)));
  return p;
}

// Every reader of a user file, with the shipped file it is fed mutations of.
// A new reader is one more entry here.
std::vector<ReaderCase> readers(const std::filesystem::path& scratch) {
  const auto manifest = small_manifest(scratch);
  const auto test_file = scratch / "w7.89_06.csv";
  return {
      {"compression CSV", kData + "compression/synthetic_couscous.csv", 3000,
       [](const std::string& b, const std::string& f) { fit::parse_compression_csv(b, f, {}); }, ""},
      {"compression CSV with --column", kData + "compression/synthetic_couscous_de.csv", 1500,
       [o = german_columns()](const std::string& b, const std::string& f) { fit::parse_compression_csv(b, f, o); }, ""},
      {"compression manifest", kData + "compression/lab_export/manifest.csv", 1000,
       [](const std::string& b, const std::string& f) { fit::parse_compression_csv(b, f, {}); }, ""},
      {"compression test file", kData + "compression/lab_export/w7.89_06.csv", 1000,
       [manifest, test_file](const std::string& b, const std::string&) {
         write_bytes(test_file, b);
         fit::read_compression_csv(manifest.string(), {});
       },
       test_file.string()},
      {"measured curve CSV", kData + "oedometer/measured_F0.5N.csv", 1500,
       [](const std::string& b, const std::string& f) { parse_measured_curve(b, f); }, ""},
      {"measured curve CSV with ';'", kData + "oedometer/measured_F0.5N_de.csv", 1000,
       [](const std::string& b, const std::string& f) { parse_measured_curve(b, f); }, ""},
      {"scene TOML", kData + "scenes/oedometer.toml", 2000,
       [](const std::string& b, const std::string& f) { dem::parse_scene(b, f); }, ""},
      {"stored packing", small_packing(scratch), 1000,
       [](const std::string& b, const std::string& f) { dem::parse_packing(b, f); }, ""},
  };
}

TEST(ReaderMutation, EveryMutationEndsInAResultOrACleanRefusal) {
  const auto scratch = scratch_dir("reader_mutation");
  std::size_t total = 0;
  for (const ReaderCase& r : readers(scratch)) {
    const Tally t = run_mutations(r, kSeed, scratch);
    total += t.accepted + t.refused + t.failures.size();
    for (const auto& f : t.failures) ADD_FAILURE() << f;
    // Not vacuous: the mutations both break files and leave some readable.
    EXPECT_GT(t.refused, r.cases / 10) << r.name;
    EXPECT_GT(t.accepted, 0u) << r.name;
    std::printf("  %-32s %5zu cases: %5zu read, %5zu refused, %zu failed\n", r.name.c_str(), r.cases, t.accepted,
                t.refused, t.failures.size());
  }
  EXPECT_GE(total, 10000u);
}

// One command run on a mutated file: a result (exit 0, output written) or a
// refusal (exit 2 naming the file, or exit 3) with no output folder.
void expect_clean_cli(const std::string& args, const std::string& file, const std::filesystem::path& out,
                      const std::string& what) {
  std::filesystem::remove_all(out);
  const CliResult r = run_cli(args + " --out " + out.string());
  const bool exists = std::filesystem::exists(out);
  if (r.status == 0) {
    EXPECT_TRUE(exists) << what;
  } else if (r.status == 2) {
    EXPECT_NE(r.out.find("swelldem: input error: " + file), std::string::npos) << what << "\n" << r.out;
    EXPECT_FALSE(exists) << what;
  } else if (r.status == 3) {
    EXPECT_NE(r.out.find("swelldem: numerical error: "), std::string::npos) << what << "\n" << r.out;
    EXPECT_FALSE(exists) << what;
  } else {
    ADD_FAILURE() << what << ": exit " << r.status << "\n" << r.out;
  }
}

TEST(ReaderMutation, ThroughTheCommandLine) {
  const auto dir = scratch_dir("reader_mutation_cli");
  const auto predicted = dir / "curve.csv";
  {
    std::ofstream p(predicted);
    p << "x,dh_h0\n";
    for (int i = 0; i <= 100; ++i) p << 0.00495 * i << "," << 0.2 * 0.00495 * i << "\n";
  }
  struct Command {
    std::string seed, name, args;  // args: before the file
    std::size_t cases;
  };
  const std::vector<Command> commands{
      {kData + "compression/synthetic_couscous.csv", "long.csv", "fit --no-plot", 100},
      {kData + "compression/synthetic_couscous_de.csv", "de.csv",
       "fit --no-plot --column test_id=Probe --column w_percent=Wassergehalt --column diameter=Durchmesser "
       "--column displacement=Weg --column force=Kraft",
       50},
      {kData + "oedometer/measured_F0.5N.csv", "measured.csv",
       "compare --no-plot --predicted " + predicted.string() + " --measured", 100},
  };
  std::size_t n = 0;
  for (const auto& c : commands) {
    const std::string seed = read_file(c.seed);
    const auto file = (dir / c.name).string();
    for (std::size_t i = 0; i < c.cases; ++i, ++n) {
      write_bytes(file, mutated(seed, kSeed + 1, i));
      expect_clean_cli(c.args + " " + file, file, dir / "out", c.name + " case " + std::to_string(i));
    }
  }
  EXPECT_EQ(n, 250u);
}

// The command line's numeric options fed hostile texts (overflow, underflow, beyond the magnitude
// bound, not finite, another base, a sign on a count, trailing text): each run ends in a result
// without a non-finite figure (exit 0), a usage error (exit 1), or a refusal naming the option
// (exit 2); never a crash, a raw exception or a NaN printed as a result.
TEST(ReaderMutation, NumericOptionsEndInAResultOrARefusalNamingTheOption) {
  const std::vector<std::string> texts{"1e308", "-1e308", "1e999", "1e-400", "nan", "inf", "-inf", "0x10", "010",
                                       "9223372036854775808", "-1", "1e30", "1e-30", "-0", "+5", "1.5e", "1e31"};
  struct Option {
    std::string command, option, named;  // a refusal names the option, or the parameter it sets
  };
  const std::vector<Option> options{
      {"model1d", "--K0", "K0"},          {"model1d", "--beta", "beta"},
      {"model1d", "--gamma", "gamma"},    {"model1d", "--alpha-r", "alpha"},
      {"model1d", "--p", "p"},            {"model1d", "--x-max", "x-max"},
      {"model1d", "--points", "points"},  {"regime-map --out '' --plot '' --np 3 --ngamma 3", "--p-min", "p/K0"},
      {"regime-map --out '' --plot '' --np 3 --ngamma 3", "--gamma-max", "gamma"},
      {"regime-map --out '' --plot '' --np 3", "--ngamma", "ngamma"}};
  std::size_t results = 0, refusals = 0;
  for (const auto& [command, option, named] : options)
    for (const auto& text : texts) {
      const std::string what = command + " " + option + " " + text;
      const CliResult r = run_cli(command + " " + option + "=" + text);
      if (r.status == 0) {
        ++results;
        for (const char* bad : {"nan", "inf"})
          EXPECT_EQ(r.out.find(bad), std::string::npos) << what << "\n" << r.out;
      } else if (r.status == 2) {
        ++refusals;
        EXPECT_TRUE(r.out.find(option) != std::string::npos || r.out.find(named) != std::string::npos)
            << what << "\n" << r.out;
        std::size_t run = 0, longest = 0;  // no 310-digit limit of a double printed
        for (char ch : r.out) longest = std::max(longest, run = std::isdigit(static_cast<unsigned char>(ch)) ? run + 1 : 0);
        EXPECT_LT(longest, 30u) << what << "\n" << r.out;
      } else {
        EXPECT_EQ(r.status, 1) << what << "\n" << r.out;
      }
    }
  EXPECT_GT(results, 0u);
  EXPECT_GT(refusals, options.size() * 4);
}

// Packings edited by hand into states the box cannot hold are refused naming the JSON path of the
// value, never run (a run would end in a stability guard's advice instead).
TEST(ReaderMutation, ImpossiblePackingsAreRefusedNamingTheirPath) {
  const auto scratch = scratch_dir("reader_mutation_packing");
  const std::string text = read_file(small_packing(scratch));
  const auto j = nlohmann::json::parse(text);
  const double width = j["scene"]["width"].get<double>(), plate = j["loaded"]["plate"]["y"].get<double>();
  struct Edit {
    std::string path;  // the JSON path the refusal names
    std::function<void(nlohmann::json&)> edit;
  };
  const std::vector<Edit> edits{
      {"loaded.particles.x[2]", [](nlohmann::json& p) { p["loaded"]["particles"]["x"][2] = -1e-3; }},
      {"loaded.particles.x[0]", [&](nlohmann::json& p) { p["loaded"]["particles"]["x"][0] = width * 1.5; }},
      {"loaded.particles.y[1]", [&](nlohmann::json& p) { p["loaded"]["particles"]["y"][1] = plate * 2; }},
      {"deposited.particles.y[3]", [](nlohmann::json& p) { p["deposited"]["particles"]["y"][3] = -0.5; }},
      {"loaded.plate.y", [](nlohmann::json& p) { p["loaded"]["plate"]["y"] = -1.0; }},
      {"loaded.particles.vx[4]", [](nlohmann::json& p) { p["loaded"]["particles"]["vx"][4] = 1e300; }},
  };
  for (const auto& e : edits) {
    nlohmann::json p = j;
    e.edit(p);
    try {
      dem::parse_packing(p.dump(), "hand.json");
      ADD_FAILURE() << e.path << ": accepted";
    } catch (const InputError& err) {
      EXPECT_EQ(err.where().column_name, e.path) << err.what();
      EXPECT_EQ(err.where().file, "hand.json");
    }
  }
  EXPECT_NO_THROW(dem::parse_packing(text, "as_prepared.json"));
}

}  // namespace
}  // namespace swelldem::test
