#!/usr/bin/env bash
# The benchmarks in one command: set-up, build, then every product benchmark, each printing its
# table (docs/benchmarks.md records the final figures). Run on a quiet machine: one benchmark at a time.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
B=build/bench
"$B/fit_bench"
"$B/fit_bench" decisions
"$B/dem_bench" throughput
"$B/dem_bench" kernels
"$B/dem_bench" scaling
"$B/dem_bench" threads
bash bench/peers/run.sh
"$B/dem_bench" prepare 32 0.5
"$B/dem_bench" reload 32
"$B/prediction_bench" members 0.5 64
"$B/prediction_bench" coverage 0.5
"$B/prediction_bench" coverage 2
