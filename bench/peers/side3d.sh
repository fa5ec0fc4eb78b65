#!/usr/bin/env bash
# swelldem against LAMMPS on the same 3D cylinder cell, the same grains, one thread, interleaved.
#   bash bench/peers/side3d.sh [steps] [repetitions] [counts...]   (defaults: 20000, 3, 1000 4000)
# For each grain count, dem_bench prepares swelldem's 3D packing once (16 mm cylinder, F = 0.5 N)
# and writes it twice: as a LAMMPS data file (dem_bench lammps_data FILE 3 n) and as a swelldem
# packing file. Then, `repetitions` times: LAMMPS (swell3d.lmp on the data file, at swelldem's first
# swelling time step, force, k0 and diameter, and its swelling schedule (the timed steps are the
# first of a schedule of the scene's `steps`); the loop time of its timed swelling run) and swelldem
# (dem_bench swell3d: the rate driver's swelling steps from the loaded packing) one after the
# other. Printed: CPU us per grain-step of each and their ratio per repetition (LAMMPS's plate is a
# layer of extra spheres, not counted as grains). Run it on a quiet machine.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bench=${DEM_BENCH:-$root/build/bench/dem_bench}
steps=${1:-20000}
reps=${2:-3}
shift $(($# < 2 ? $# : 2))
counts=("$@")
((${#counts[@]})) || counts=(1000 4000)
[[ -x $bench ]] || { echo "side3d.sh: $bench not found: build the project first (cmake --build build)" >&2; exit 1; }
# shellcheck source=bench/peers/common.sh
source "$here/common.sh" side3d.sh

echo "3D cylinder cell, one thread, $steps timed swelling steps per run; $(lmp -h | sed -n 's/^Large-scale.* Simulator - //p')"
printf '%-7s %-4s %18s %18s %8s\n' grains rep "LAMMPS cpu us/g-st" "swelldem cpu us/g-st" ratio
for n in "${counts[@]}"; do
  info=$("$bench" lammps_data "$work/cell.data" 3 "$n" "$work/cell.json")
  field() { awk -v k="$1" '{ for (i = 1; i < NF; ++i) if ($i == k) print $(i + 1) }' <<< "$info"; }
  for rep in $(seq 1 "$reps"); do
    lmp -in "$here/swell3d.lmp" -log "$work/log.lammps" -screen none -var data "$work/cell.data" -var steps "$steps" \
      -var dt "$(field dt)" -var force "$(field force)" -var k0 "$(field k0)" -var diameter "$(field diameter)" \
      -var schedule "$(field schedule)"
    grep -q '^timed:' "$work/log.lammps" || { echo "side3d.sh: LAMMPS did not finish its timed run" >&2; exit 1; }
    lm=$(awk -v g="$n" '/^Loop time of/ { t = $4; s = $9 } /% CPU use/ { c = $1 + 0 }
                        END { printf "%.4f", 1e6 * t * c / 100 / s / g }' "$work/log.lammps")
    sw=$("$bench" swell3d "$work/cell.json" "$steps" 1 | awk '/^swelldem/ { print $5 }')
    awk -v n="$n" -v r="$rep" -v lm="$lm" -v sw="$sw" \
      'BEGIN { printf "%-7d %-4s %18.4f %18.4f %7.2fx\n", n, r, lm, sw, lm / sw }'
  done
done
