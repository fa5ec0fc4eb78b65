// swelldem — command line front end. One subcommand per task; see --help.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "swelldem/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "swelldem: fit the stiffness law of swelling and softening particles and predict oedometer curves "
      "with an embedded 2D DEM (Vego et al., 'A simple discrete approach to explore the response of swelling "
      "and softening particles')."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "swelldem 0.1.0");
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const swelldem::InputError& e) {
    std::fprintf(stderr, "swelldem: input error: %s\n", e.what());
    return 2;
  } catch (const swelldem::NumericalError& e) {
    std::fprintf(stderr, "swelldem: numerical error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swelldem: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
