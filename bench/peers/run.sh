#!/usr/bin/env bash
# swelldem against LAMMPS on the same scene, one thread, interleaved repetitions.
#   bash bench/peers/run.sh [steps] [repetitions]      (defaults: 100000 swelling steps, 3)
# Installs Debian's lammps if `lmp` is missing (needs root), writes the prepared default packing
# as a LAMMPS data file (build/bench/dem_bench lammps_data), then runs swelldem's swelling phase
# (dem_bench throughput: CPU time of the swelling steps) and LAMMPS's (swell.lmp: the loop time
# of the timed run) one after the other, `repetitions` times, and prints us/step, particle-steps/s
# and the ratio of each repetition. Run it on a quiet machine (e.g. under the team's heavy lock).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bench=${DEM_BENCH:-$root/build/bench/dem_bench}
steps=${1:-100000}
reps=${2:-3}
[[ -x $bench ]] || { echo "run.sh: $bench not found: build the project first (cmake --build build)" >&2; exit 1; }
# shellcheck source=bench/peers/common.sh
source "$here/common.sh" run.sh
info=$("$bench" lammps_data "$work/packing.data")
field() { awk -v k="$1" '{ for (i = 1; i < NF; ++i) if ($i == k) print $(i + 1) }' <<< "$info"; }
particles=$(field particles)
dt=$(field dt)
echo "scene: $particles particles, F = $(field force) N, dt = $dt s, $steps swelling steps, one thread; $(lmp -h | sed -n 's/^Large-scale.*- \(.*\)$/\1/p;/^LAMMPS (/p' | head -1)"
printf '%-4s %14s %16s %14s %16s %8s\n' rep "swelldem us/st" "swelldem pst/s" "LAMMPS us/st" "LAMMPS pst/s" ratio
for rep in $(seq 1 "$reps"); do
  sw=$("$bench" throughput "$steps" | sed -n 's/.* \([0-9.]*\) us\/step.*/\1/p')
  lmp -in "$here/swell.lmp" -log "$work/log.lammps" -screen none -var data "$work/packing.data" -var steps "$steps" \
    -var dt "$dt" -var force "$(field force)" -var width "$(field width)" -var k0 "$(field k0)"
  # The last "Loop time" is the timed swelling run.
  loop=$(awk '/^Loop time of/ { t = $4; n = $9 } END { print t, n }' "$work/log.lammps")
  lm=$(awk -v l="$loop" 'BEGIN { split(l, a, " "); printf "%.3f", 1e6 * a[1] / a[2] }')
  awk -v sw="$sw" -v lm="$lm" -v n="$particles" -v r="$rep" \
    'BEGIN { printf "%-4s %14.2f %16.4g %14.2f %16.4g %7.2fx\n", r, sw, n / sw * 1e6, lm, n / lm * 1e6, lm / sw }'
done
