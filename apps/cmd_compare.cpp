// swelldem compare — measured against predicted Δh/h0, with residual metrics.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "input_cli.hpp"
#include "swelldem/compare/compare.hpp"
#include "swelldem/io/output.hpp"
#include "swelldem/report/compare_report.hpp"
#include "options.hpp"

namespace swelldem::cli {

void add_compare(CLI::App& root) {
  struct Options {
    std::string measured, predicted, out = "compare_out";
    double tau_h = -1.0;
    double x_max = 0.5;
    double t0_h = 0.0, h0_mm = 0.0;
    bool json = false, no_plot = false;
    ReadWords input;
  };
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand(
      "compare",
      "Compare a measured dh/h0 curve with a predicted one (a DEM curve.csv): RMSE, MAE, max |error|, bias, R2. "
      "A time axis is mapped to x with eq. 3 (tau given or fitted). The prediction is interpolated linearly in x; "
      "measured points outside its x range are reported and left out. Residual = predicted - measured.");
  c->add_option("--measured", o->measured,
                "measured curve CSV: x (fraction) or time_s/time_min/time_h, and dh_h0 (fraction) or dh_h0_percent; or a "
                "logger file: time and a height ('Height (mm)', any length unit), settlement/dial (positive when the "
                "sample gets shorter) or swell reading")
      ->required()
      ->check(input_file());
  c->add_option("--predicted", o->predicted, "predicted curve CSV with columns x and dh_h0 (swelldem simulate's curve.csv)")
      ->required()
      ->check(input_file());
  add_input_options(*c, o->input, measured_column_roles(), "measured curve");
  add_logger_options(*c, o->t0_h, o->h0_mm);
  c->add_option("--tau-h", o->tau_h, "tau of eq. 3 in hours for a time axis, as in calibrate and synth-oedometer "
                                     "[default: fitted with Ceres]")
      ->check(positive());
  c->add_option("--x-max", o->x_max, "x_max of eq. 3 for a time axis (fraction)")
      ->capture_default_str()
      ->check(positive());
  c->add_option("--out", o->out, "folder for residuals.csv, compare.png and compare.json")->capture_default_str();
  c->add_flag("--no-plot", o->no_plot, "do not draw compare.png");
  c->add_flag("--json", o->json, "print one JSON object on stdout instead of a table");
  c->callback([o] {
    io::OutputDir out(o->out, {o->measured, o->predicted});
    const MeasuredCurve measured =
        read_measured_curve(o->measured, read_options(o->input), logger_options(o->t0_h, o->h0_mm));
    const PredictedCurve predicted = read_predicted_curve(o->predicted);
    CompareOptions options;
    options.x_max = o->x_max;
    if (o->tau_h != -1.0) options.tau = o->tau_h * 3600.0;  // hours on the command line, seconds inside
    const CompareResult result = compare(measured, predicted, options);
    auto j = report::to_json(result);
    j["measured"] = {{"file", o->measured}, {"sha256", io::sha256_file(o->measured)}};
    j["predicted"] = {{"file", o->predicted}, {"sha256", io::sha256_file(o->predicted)}};
    out.write("residuals.csv", report::residuals_csv(result));
    out.write("compare.json", j.dump(2) + "\n");
    if (!o->no_plot) report::plot_compare(out.path("compare.png"), result, predicted);
    out.commit();
    if (o->json)
      std::printf("%s\n", j.dump(2).c_str());
    else
      std::printf("%s  written to %s/\n", report::compare_text(result).c_str(), o->out.c_str());
  });
}

}  // namespace swelldem::cli
