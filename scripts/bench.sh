#!/usr/bin/env bash
# The benchmarks in one command: set-up, build, then every benchmark that compares against the
# STORED references (about 7 min on one core): the fitter's time and error against noise, the
# DEM's run time against error at F = 0.5 N, the kernel specialisations, the time-step re-estimate
# and the statistics of the stored many-seed study. Tables go to stdout and bench/results/.
#   --full  also regenerates the references and the seed studies first (hours: the 0.5 N seed
#           study alone is about 75 s of CPU per seed; SEEDS=N seeds, default 280 as stored, in two
#           processes; then the 5 N study, seeds 1-21: seed 15 stops by the overlap guard in one setting
#           and is left out, so 20 seeds). See bench/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
B=build/bench
if [[ "${1:-}" == "--full" ]]; then
  n=${SEEDS:-280}
  "$B/dem_bench" reference
  # From scratch: `seeds` only fills in what a seed's files lack (git checkout restores the stored ones).
  rm -rf bench/results/seeds_F0.5N bench/results/seeds_F5N
  "$B/dem_bench" seeds 0.5 1 $((n / 2)) &
  "$B/dem_bench" seeds 0.5 $((n / 2 + 1)) "$n"
  wait
  "$B/dem_bench" seeds 5 1 10 &
  "$B/dem_bench" seeds 5 11 21
  wait
fi
"$B/fit_bench"
"$B/dem_bench" error
"$B/dem_bench" kernels
"$B/dem_bench" dt
"$B/dem_bench" seeds_stats 0.5 "${SEEDS:-280}"
"$B/dem_bench" seeds_stats 5 21
