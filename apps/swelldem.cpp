// swelldem — command line front end. One subcommand per task; see --help.
//
// Exit codes: 0 success; 1 usage (the command line does not parse: an unknown
// command or option, a missing or extra argument, text where a number is
// expected) or another error; 2 bad input (a value out of its range, an input
// file that is missing or malformed, an output that would overwrite an input
// or a folder that is not swelldem's); 3 numerical failure.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"
#include "swelldem/io/interrupt.hpp"

namespace {

// "swelldem frobnicate": the first word must be a command (or --help, --version).
bool unknown_command(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') {
      const std::string flag = argv[i];
      if (flag == "-h" || flag == "--help" || flag == "--version") continue;
      std::fprintf(stderr, "swelldem: unknown option '%s' before the command (swelldem --help lists the commands)\n",
                   argv[i]);
      return true;
    }
    for (const auto* sub : app.get_subcommands({})) if (sub->get_name() == argv[i]) return false;
    std::string names;
    for (const auto* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
    std::fprintf(stderr, "swelldem: unknown command '%s'; the commands are: %s (swelldem --help explains each)\n",
                 argv[i], names.c_str());
    return true;
  }
  return false;
}

// The commands whose members spread over MPI ranks; under mpirun any other runs on rank 0 alone.
bool distributed(const std::string& command) {
  return command == "calibrate" || command == "sweep" || command == "prepare" || command == "infer";
}

// The first word that is not an option: the command.
std::string command_word(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (argv[i][0] != '-') return argv[i];
  return {};
}

// How a run ended: its exit code, for a failure what to print on stderr (empty when printed
// already), and whether the other ranks know of it already.
struct Ending {
  int code = 0;
  std::string message;
  bool settled = false;
};

Ending run(int argc, char** argv) {
  namespace distribute = swelldem::distribute;
  CLI::App app{
      "swelldem: fit the stiffness law of swelling and softening particles and predict oedometer curves "
      "with an embedded 2D DEM (Vego et al., 'A simple discrete approach to explore the response of swelling "
      "and softening particles'). Exit codes: 0 success, 1 usage error, 2 bad input, 3 numerical failure."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "swelldem " SWELLDEM_VERSION);
  swelldem::cli::add_model1d(app);
  swelldem::cli::add_regime_map(app);
  swelldem::cli::add_prepare(app);
  swelldem::cli::add_simulate(app);
  swelldem::cli::add_compare(app);
  swelldem::cli::add_calibrate(app);
  swelldem::cli::add_sweep(app);
  swelldem::cli::add_synth_oedometer(app);
  swelldem::cli::add_fit(app);
  swelldem::cli::add_synth_compression(app);
  swelldem::cli::add_infer(app);
  swelldem::cli::check_every_number(app);  // last: every numeric option is declared
  if (distribute::is_root() && unknown_command(app, argc, argv)) return {1, {}};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ValidationError& e) {  // a value refused by its option's check
    if (distribute::is_root()) app.exit(e);
    return {2, {}};
  } catch (const CLI::ParseError& e) {
    if (!distribute::is_root()) return {e.get_exit_code() == 0 ? 0 : 1, {}};  // rank 0 prints it
    const int code = app.exit(e);  // prints help, the version or the error
    return {code == 0 ? 0 : 1, {}};
  } catch (const swelldem::InputError& e) {
    return {2, std::string("input error: ") + e.what()};
  } catch (const swelldem::NumericalError& e) {
    return {3, std::string("numerical error: ") + e.what()};
  } catch (const std::exception& e) {
    return {1, std::string("error: ") + e.what()};
  } catch (const distribute::RankFinished&) {
    return {0, {}, true};  // this rank's members went to rank 0, which writes the results
  } catch (const distribute::RootFailed& e) {
    return {e.code, {}, true};  // rank 0 failed before the members and reported why
  }
  return {0, {}};
}

// Under mpirun another rank's own errors are printed with its rank; none is left waiting.
int finish(const Ending& e) {
  namespace distribute = swelldem::distribute;
  if (e.code == 0 || e.settled) return e.code;
  const auto next = distribute::after_failure(e.code);
  if (next == distribute::AfterFailure::quiet || e.message.empty()) {
    if (next == distribute::AfterFailure::report_and_abort) distribute::abort_job(e.code);
    return e.code;
  }
  const std::string who = distribute::is_root() ? "" : "rank " + std::to_string(distribute::rank()) + ": ";
  std::fprintf(stderr, "swelldem: %s%s\n", who.c_str(), e.message.c_str());
  if (next == distribute::AfterFailure::report_and_abort) distribute::abort_job(e.code);
  return e.code;
}

}  // namespace

int main(int argc, char** argv) {
  namespace distribute = swelldem::distribute;
  swelldem::io::install_interrupt_cleanup();  // first: every thread started later inherits its signal mask
  const distribute::Session mpi(argc, argv);  // MPI's own threads start here, with that mask
  if (distribute::ranks() > 1 && !distributed(command_word(argc, argv))) {
    const std::string c = command_word(argc, argv);
    if (!distribute::is_root()) return 0;
    distribute::rank0_alone();
    if (!c.empty())
      std::fprintf(stderr, "swelldem: '%s' runs on rank 0 alone (only calibrate, sweep, prepare and infer spread over ranks)\n",
                   c.c_str());
  }
  if (!distribute::is_root() && std::freopen("/dev/null", "w", stdout) == nullptr) return 1;
  return finish(run(argc, argv));
}
