// report/infer_report.hpp — how an inverse calibration leaves the program.
//
// One function writes every file of an InferResult into a staged output folder, committed once
// all are written: posterior.csv (the joint posterior's samples, equally weighted: chain, k0,
// beta_k, gamma_k, tau in SI, ln posterior), compression_posterior.csv (the same for the
// compression tests alone), predictive.csv (per curve: x, mean, lo, hi, sd of the posterior
// predictive band for one more lab sample), design.csv (every DEM design point per curve with its
// mean curve's final value), infer.json (posterior.<name>.{mean, sd, ci95}, the compression-only
// posterior beside it, correlations, dem_runs, wall_s, diagnostics), corner.png (pairs of the
// compression-only and the joint posterior), band_<k>.png (each measured curve against its
// predictive band) and report.md, which leads with what moved and refers only to files beside it.
// infer.json also gives, per parameter, the box it was sampled in and the bound its posterior sits
// on (`box`, `at_box_edge`), and per curve the packing scatter's effective degrees of freedom
// (`scatter_dof`) beside the count of its residuals (`scatter_residuals`, `scatter_residual_dof`).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swelldem/io/output.hpp"
#include "swelldem/workflow/infer.hpp"

namespace swelldem::report {

// infer_posterior(), then every file into options.out. Returns the files.
std::vector<std::string> infer_and_write(const InferOptions& options, bool plots, InferResult& result);
std::vector<std::string> write_inference(const io::OutputDir& out, const InferResult& r, bool plots);
// infer.json, also printed by `infer --json`.
nlohmann::json inference_json(const InferResult& r);
// What the posterior rests on that its intervals do not show (infer/caveats.hpp), one sentence each
// with what to do, in the command's options: in report.md, infer.json's `warnings` and on stderr.
std::vector<std::string> inference_warnings(const InferResult& r);
// What `swelldem infer` prints: what moved, by how much, what stayed at the prior.
std::string inference_text(const InferResult& r, const std::string& out);

}  // namespace swelldem::report
