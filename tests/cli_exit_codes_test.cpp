// Exit codes of the `swelldem` program (apps/swelldem.cpp, apps/options.hpp), command by command:
// 0 success, 1 usage (the command line does not parse), 2 bad input (a value out of its range named
// by its option, an input that is not a readable file), 3 numerical failure. A refused run leaves
// no output behind.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/cli.hpp"

namespace {
namespace fs = std::filesystem;
using swelldem::test::run_cli;

struct Case {
  std::string args;      // {d} is the scratch folder
  int status;
  std::string message;   // a part of the output
};

std::string with_dir(std::string s, const std::string& dir) {
  for (auto i = s.find("{d}"); i != std::string::npos; i = s.find("{d}")) s.replace(i, 3, dir);
  return s;
}

const std::string kCompression = std::string(SWELLDEM_SOURCE_DIR) + "/data/compression/synthetic_couscous.csv";

// A scratch folder per test (ctest runs the tests of this file in parallel).
fs::path fixtures() {
  const auto dir =
      swelldem::test::scratch_dir(std::string("cli_exit_codes_") + testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir / "afolder");
  std::ofstream(dir / "pred.csv") << "x,dh_h0\n0,0\n0.1,0.01\n0.2,0.02\n0.3,0.03\n0.4,0.04\n0.5,0.05\n";
  // Falling while the prediction rises: τ cannot be identified.
  std::ofstream(dir / "falling.csv") << "time_h,dh_h0\n1,0\n2,-0.01\n3,-0.02\n4,-0.03\n5,-0.04\n";
  std::ofstream(dir / "rising.csv") << "time_h,dh_h0\n1,0.01\n2,0.02\n3,0.025\n4,0.03\n5,0.035\n";
  // A scene whose DEM fails at once: a refusal that must come before the run shows as exit 2, not 3.
  std::ofstream(dir / "fails.toml") << "settle_max_steps = 1\n";
  fs::create_directories(dir / "in");
  fs::copy_file(kCompression, dir / "in" / "comp.csv");
  return dir;
}

void check(const std::vector<Case>& cases) {
  const auto dir = fixtures();
  for (const auto& c : cases) {
    const std::string args = with_dir(c.args, dir.string());
    const auto r = run_cli(args);
    EXPECT_EQ(r.status, c.status) << "swelldem " << args << "\n" << r.out;
    const std::string message = with_dir(c.message, dir.string());
    EXPECT_NE(r.out.find(message), std::string::npos) << "swelldem " << args << ": '" << message << "' not in\n"
                                                       << r.out;
    if (c.status != 0) {
      EXPECT_FALSE(fs::exists(dir / "out")) << "swelldem " << args << " left output";
    }
    fs::remove_all(dir / "out");
  }
}

const std::string kSmall = " --set n_particles=30 --set steps=2000 --set curve_points=4 --quiet --no-plot ";

TEST(CliExitCodes, Program) {
  check({
      {"", 1, "A subcommand is required"},
      {"frobnicate", 1, "unknown command 'frobnicate'; the commands are: model1d, regime-map, "},
      {"frobnicate", 1, "simulate, compare, calibrate, sweep, synth-oedometer, fit, synth-compression"},
      {"--frobnicate", 1, "unknown option '--frobnicate'"},
      {"--help", 0, "Exit codes: 0 success, 1 usage error, 2 bad input, 3 numerical failure"},
      {"--version", 0, "swelldem 0.3.0"},
  });
}

TEST(CliExitCodes, Simulate) {
  check({
      {"simulate --bogus --out {d}/out", 1, "--bogus"},
      {"simulate --force abc --out {d}/out", 1, "--force"},
      {"simulate --force -1 --out {d}/out", 2, "--force: invalid scene: force = -1 N: the top plate needs"},
      {"simulate --force nan --out {d}/out", 2, "--force: expected a finite number, got NaN"},
      {"simulate --vtk-every -1 --out {d}/out", 2, "--vtk-every"},
      {"simulate --config {d}/afolder --out {d}/out", 2, "--config: '{d}/afolder': it is a directory, not a file"},
      {"simulate --config {d}/nothere.toml --out {d}/out", 2, "--config: '{d}/nothere.toml': the file does not exist"},
      {"simulate --set n_particles=100000000 --out {d}/out", 2, "more than the 4 GiB a run may use"},
      {"simulate --set n_particles=2147483648 --out {d}/out", 2, "2147483648 is out of range for n_particles"},
      {"simulate --packing {d}/afolder --out {d}/out", 2, "--packing: '{d}/afolder': it is a directory, not a file"},
      {"simulate" + kSmall + "--out {d}/out2", 0, ""},
      // Every count and every thread count has a bound, checked before any work.
      {"simulate --set steps=9223372036854775807 --out {d}/out", 2,
       "--set steps=9223372036854775807: invalid scene: steps = 9223372036854775807: with 407 particles"},
      {"simulate --threads 1000 --out {d}/out", 2, "--threads: must be a whole number from 0 to"},
      {"simulate --set mu=1e308 --out {d}/out", 2, "--set mu=1e308: '1e308' is not a valid value for mu: expected a "
                                                   "number of magnitude at most 1e+30"},
      {"simulate --set seed=-1 --out {d}/out", 2, "--set seed=-1"},
      {"prepare --set seed=18446744073709551615 --count 2 --out {d}/out", 2,
       "--count: 2 seeds from seed = 18446744073709551615 pass the largest seed"},
      {"simulate --out {d}/" + std::string(300, 'x'), 2, "is 300 bytes long"},
  });
}

TEST(CliExitCodes, Prepare) {
  check({
      {"prepare", 1, "--out is required"},
      {"prepare --count 0 --out {d}/out", 2, "--count"},
      {"prepare --config {d}/afolder --out {d}/out", 2, "--config: '{d}/afolder': it is a directory, not a file"},
      {"prepare --set d_min=-1 --out {d}/out", 2, "--set d_min=-1: invalid scene"},
  });
}

TEST(CliExitCodes, Compare) {
  check({
      {"compare --predicted {d}/pred.csv --out {d}/out", 1, "--measured is required"},
      {"compare --measured {d}/rising.csv --predicted {d}/pred.csv --tau-h 0 --out {d}/out", 2,
       "--tau-h: must be a finite number > 0, got 0"},
      {"compare --measured {d}/rising.csv --predicted {d}/pred.csv --tau-h -5 --out {d}/out", 2, "--tau-h"},
      {"compare --measured {d}/rising.csv --predicted {d}/pred.csv --tau-h nan --out {d}/out", 2, "--tau-h"},
      {"compare --measured {d}/rising.csv --predicted {d}/pred.csv --x-max 0 --out {d}/out", 2, "--x-max"},
      {"compare --measured {d}/rising.csv --predicted {d}/pred.csv --x-max nan --out {d}/out", 2, "--x-max"},
      {"compare --measured {d}/rising.csv --predicted {d}/pred.csv --x-max inf --out {d}/out", 2, "--x-max"},
      {"compare --measured {d}/afolder --predicted {d}/pred.csv --out {d}/out", 2, "is a directory, not a file"},
      {"compare --measured {d}/falling.csv --predicted {d}/pred.csv --no-plot --out {d}/out", 3,
       "τ cannot be identified"},
  });
}

TEST(CliExitCodes, Calibrate) {
  check({
      {"calibrate --bogus --out {d}/out", 1, "--bogus"},
      {"calibrate --tau-h 0 --out {d}/out", 2, "--tau-h: must be a finite number > 0, got 0"},
      {"calibrate --tau-h -2 --out {d}/out", 2, "--tau-h"},
      {"calibrate --force 0 --out {d}/out", 2, "--force"},
      {"calibrate --stress-kpa inf --out {d}/out", 2, "--stress-kpa"},
      {"calibrate --window-um nan --out {d}/out", 2, "--window-um"},
      {"calibrate --noise-sd -1e-3 --out {d}/out", 2, "--noise-sd"},
      {"calibrate --noise-sd 1e308 --out {d}/out", 2, "--noise-sd: expected a number of magnitude at most 1e+30"},
      {"calibrate --tau-h 1e308 --out {d}/out", 2, "--tau-h: expected a number of magnitude at most 1e+30"},
      {"calibrate --noise-sd 1e30 --out {d}/out", 2, "--noise-sd: must be in [0, 1) (a fraction of dh/h0), got 1e30"},
      {"calibrate --seed 1 --set seed=18446744073709551600 --members 32 --out {d}/out", 2,
       "the ensemble's members: 32 seeds from seed = 18446744073709551600 pass the largest seed"},
      {"calibrate --config {d}/afolder --out {d}/out", 2, "--config: '{d}/afolder': it is a directory, not a file"},
      {"calibrate --measured {d}/afolder --out {d}/out", 2, "--measured"},
      {"calibrate --packings {d}/nothere --out {d}/out", 2, "--packings"},
      {"calibrate --compression {d}/in/comp.csv --out {d}/in", 2, "holds the input '{d}/in/comp.csv'"},
  });
}

TEST(CliExitCodes, Fit) {
  check({
      {"fit", 1, "file is required"},
      {"fit {d}/afolder", 2, "is a directory, not a file"},
      {"fit " + kCompression + " --starts 0", 2, "--starts"},
      {"fit " + kCompression + " --loss-scale nan", 2, "--loss-scale"},
      {"fit " + kCompression + " --window-um 0", 2, "--window-um"},
      {"fit " + kCompression + " --fix beta_k=0.1 --fix beta_k=0.2", 2, "--fix: beta_k is fixed twice"},
      {"fit " + kCompression + " --fix gamma_k=1e308", 2, "--fix 'gamma_k=1e308'"},
      {"fit " + kCompression + " --min-r2 nan", 2, "--min-r2"},
      {"fit " + kCompression + " --mode fastest", 2, "--mode"},
  });
}

TEST(CliExitCodes, Sweep) {
  check({
      {"sweep --f-min 0 --out {d}/out", 2, "--f-min: must be a finite number > 0"},
      {"sweep --f-min 5 --f-max 1 --out {d}/out", 2, "--f-min: 5 N is above --f-max 1 N"},
      {"sweep --forces=-2 --out {d}/out", 2, "--forces"},
      {"sweep --n 0 --out {d}/out", 2, "--n"},
      {"sweep --config {d}/afolder --out {d}/out", 2, "is a directory"},
      {"sweep --set d_min=-1 --out {d}/out", 2, "--set d_min=-1: invalid scene"},
      {"sweep --forces 0.5 0.5 --out {d}/out", 2, "the sweep's forces hold 0.5 N twice (entries 1 and 2)"},
      {"sweep --threads 100000 --out {d}/out", 2, "--threads"},
  });
}

TEST(CliExitCodes, Model1dAndRegimeMap) {
  check({
      {"model1d --K0 abc", 1, "--K0"},
      {"model1d --beta 0", 2, "--beta: must be in (0, 1], got 0"},
      {"model1d --x-max 0", 2, "--x-max"},
      {"model1d --gamma nan", 2, "--gamma"},
      {"model1d --gamma 1e308", 2, "--gamma: expected a number of magnitude at most 1e+30, got 1e+308"},
      {"model1d --gamma 1e-400", 2, "--gamma: expected a number of magnitude at most 1e+30, got one beyond"},
      {"model1d --points 1", 2, "--points"},
      {"model1d --out {d}/afolder", 2, "is a folder"},
      {"model1d --json", 0, "regime"},
      {"regime-map --np 0 --out {d}/out --plot ''", 2, "--np"},
      {"regime-map --np 10000 --ngamma 10000 --out {d}/out --plot ''", 2, "cells, more than 1e+06"},
      {"regime-map --x-max inf --out {d}/out --plot ''", 2, "--x-max"},
      {"regime-map --beta 2 --out {d}/out --plot ''", 2, "--beta"},
  });
}

TEST(CliExitCodes, Synthetic) {
  check({
      {"synth-compression", 1, "--out is required"},
      {"synth-compression --out {d}/out --displacement-step-um 0", 2, "--displacement-step-um"},
      {"synth-compression --out {d}/out --displacement-step-um 1e-9", 2, "rows"},
      {"synth-compression --out {d}/out --beta-k 0", 2, "--beta-k"},
      {"synth-compression --out {d}/out --noise-N nan", 2, "--noise-N"},
      {"synth-oedometer", 1, "--out is required"},
      {"synth-oedometer --out {d}/out --tau-h 0", 2, "--tau-h"},
      {"synth-oedometer --out {d}/out --noise -1", 2, "--noise"},
      {"synth-oedometer --config {d}/afolder --out {d}/out", 2, "is a directory"},
      // Refused before the DEM: the scene's DEM would stop at its first step (exit 3).
      {"synth-oedometer --config {d}/fails.toml --out {d}/out --t-end-h 1000 --quiet", 2,
       "--t-end-h: t = 1000 h maps to x = 0.5000"},
      {"synth-oedometer --config {d}/fails.toml --out {d}/out --quiet", 3, "did not settle"},
  });
}

}  // namespace
