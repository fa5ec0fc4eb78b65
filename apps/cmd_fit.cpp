// swelldem fit — k0, beta_k, gamma_k of eq. 2 from single-particle compression tests.
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "fit_cli.hpp"
#include "input_cli.hpp"
#include "swelldem/error.hpp"
#include "swelldem/fit/compression.hpp"
#include "swelldem/fit/lack_of_fit.hpp"
#include "swelldem/report/fit_report.hpp"
#include "swelldem/fit/stiffness_fit.hpp"
#include "swelldem/io/output.hpp"
#include "options.hpp"

namespace swelldem::cli {

void add_fit(CLI::App& root) {
  struct Options {
    std::string file, out;
    bool json = false, no_plot = false;
    double window_um = 25.0;
    double diameter_um = 0.0;
    FitWords fit;
    RecordCli record;
    ReadWords input;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand(
      "fit",
      "Fit eq. 2, k(x) = k0 [beta_k + (1 - beta_k) exp(-gamma_k x)], to single-particle compression tests "
      "(long-format CSV: test_id; w_percent or x; displacement_um|_mm|_m; force_N|_mN; optional "
      "diameter_um|_mm|_m; or a manifest of per-test machine files). Per test: the contact, tare and noise from the "
      "readings (--contact), the first loading branch re-zeroed there (and ended at a brittle break with --at-break end), then the apparent "
      "stiffness k~ = sum(F d)/sum(d^2) over 0 < d <= window, k = k~/(2r); cyclic tests also get per-cycle loading "
      "and unloading stiffness and the relaxation of each hold. "
      "beta_k is fitted when the data identify it and fixed at 0.01 (the paper's Table 1) otherwise (--beta). "
      "Uncertainty: ceres::Covariance scaled by the reduced chi2 of the group means, 95 % intervals with Student t "
      "(water contents - free parameters dof). A lack-of-fit test checks eq. 2 against the group means: when it "
      "rejects, the results are written and printed but fit exits 3 (--accept-lack-of-fit). Unidentifiable or "
      "rank-deficient fits are refused with advice (exit 3).");
  c->add_option("file", o->file, "compression-test CSV, or a manifest (a CSV with a file column, one row per test)")
      ->required()
      ->check(input_file());
  add_input_options(*c, o->input, fit::compression_column_roles(), "compression-test CSV (with a manifest: its test files)");
  c->add_option("--out", o->out, "results folder: fit.json (with per-test contact, noise, flags and cycles), residuals.csv, fit.png (written atomically)");
  c->add_flag("--json", o->json, "print one JSON object on stdout instead of a table");
  c->add_flag("--no-plot", o->no_plot, "with --out: do not draw fit.png");
  c->add_option("--window-um", o->window_um, "displacement window for the apparent stiffness (um)")
      ->check(positive())
      ->capture_default_str();
  c->add_option("--diameter-um", o->diameter_um,
                "diameter (um) for tests without one [default: the mean of the file's diameters]")
      ->check(positive());
  add_record_options(*c, o->record);
  add_fit_options(*c, o->fit);
  c->callback([o] {
    fit::CompressionOptions copt;
    copt.window = o->window_um * 1e-6;
    apply_record_options(o->record, copt);
    copt.diameter = o->diameter_um * 1e-6;
    copt.input = read_options(o->input);
    const fit::FitOptions fopt = fit_options(o->fit);
    std::optional<io::OutputClaim> claim;  // refuses an --out that holds the input before any work
    if (!o->out.empty()) claim.emplace(o->out, io::TargetKind::folder, std::vector<std::filesystem::path>{o->file});
    const fit::CompressionData data = fit::read_compression_csv(o->file, copt);
    if (claim) {  // a manifest's test files are inputs too
      const auto files = fit::input_files(data);
      const io::OutputClaim tests(o->out, io::TargetKind::folder,
                                  std::vector<std::filesystem::path>(files.begin(), files.end()));
    }
    const fit::FitResult result = fit::fit_stiffness(data, fopt);
    if (!o->out.empty()) {
      io::OutputDir out(o->out);
      report::write_fit_outputs(out, data, result, !o->no_plot);
      out.commit();
    }
    if (o->json)
      std::printf("%s\n", report::to_json(result).dump(2).c_str());
    else
      std::printf("%s", report::fit_text(data, result).c_str());
    std::fflush(stdout);
    fit::refuse_lack_of_fit(data, result);  // after the outputs: they are information
  });
}

}  // namespace swelldem::cli
