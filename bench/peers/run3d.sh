#!/usr/bin/env bash
# LAMMPS (bench/peers/swell3d.lmp) and, when Debian's yade is installed, YADE
# (bench/peers/swell3d_yade.py) on the 3D oedometer cell: cost per particle-step of the swelling
# phase at a few particle counts, one thread, repeated, on the same particles.
#   bash bench/peers/run3d.sh [steps] [repetitions] [counts...]   (defaults: 20000 steps, 3, 1000 4000)
#   DATA=FILE bash bench/peers/run3d.sh [steps] [repetitions]     times the particles of FILE instead
#                                                                   (atom_style sphere data file)
# DT (s), FORCE (N), K0 (N/m^2), DIAMETER (m) in the environment are passed to both scripts (for a
# packing of swelldem's: its first swelling time step, its force, stiffness and cylinder).
# For each count, one untimed run pours the grains in the 16 mm cylinder, places and loads the plate
# and saves that packing (write_data); then `repetitions` runs of each peer read it back and time
# `steps` swelling steps each (LAMMPS: the loop time of the last run of the log; YADE: the process
# CPU time of O.run, radii updated every 10 steps from Python). Printed per run: the loop's wall
# time per step, the CPU share LAMMPS reports for it, and the CPU time per grain-step (the plate's
# spheres are extra atoms, counted in the per-atom-step column). On a shared machine the CPU time is
# the figure to read, as an upper bound.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
steps=${1:-20000}
reps=${2:-3}
shift $(($# < 2 ? $# : 2))
counts=("$@")
((${#counts[@]})) || counts=(1000 4000)
# shellcheck source=bench/peers/common.sh
source "$here/common.sh" run3d.sh

# The scene values given in the environment, as LAMMPS -var pairs and YADE key=value words.
lmp_vars=() yade_keys=()
for pair in dt:DT force:FORCE k0:K0 diameter:DIAMETER; do
  key=${pair%%:*} env=${pair##*:}
  if [[ -n ${!env:-} ]]; then lmp_vars+=(-var "$key" "${!env}"); yade_keys+=("$key=${!env}"); fi
done

# The last loop of a log: wall seconds, steps, atoms, CPU share (%).
last_loop() {
  awk '/^Loop time of/ { t = $4; n = $9; a = $12 } /% CPU use/ { c = $1 + 0 } END { print t, n, a, c }' "$1"
}
grains_of() { awk '/^timed:/ { print $2 }' "$1"; }
# One row of the table: peer, wall seconds, steps, atoms, CPU share (%), grains, repetition.
row() {
  awk -v p="$1" -v w="$2" -v s="$3" -v a="$4" -v c="$5" -v g="$6" -v r="$7" 'BEGIN {
    printf "%-7s %-7d %-4s %6d %12.1f %8.1f %16.4f %16.4f\n", p, g, r, a, 1e6 * w / s, c, 1e6 * w * c / 100 / s / g,
           1e6 * w * c / 100 / s / a }'
}

echo "3D cylinder cell, one thread, $steps timed swelling steps; LAMMPS $(lmp -h | sed -n 's/^Large-scale.* Simulator - //p')"
printf '%-7s %-7s %-4s %6s %12s %8s %16s %16s\n' peer grains rep atoms "wall us/st" "cpu %" "cpu us/grain-st" "cpu us/atom-st"
for n in "${counts[@]}"; do
  data=${DATA:-}
  if [[ -z $data ]]; then
    data="$work/packing_$n.data"
    lmp -in "$here/swell3d.lmp" -log "$work/pour.log" -screen none -var n "$n" -var steps 0 -var save "$data" \
      "${lmp_vars[@]}"
    grep -h '^poured:' "$work/pour.log" | sed 's/^/  /'
  fi
  for rep in $(seq 1 "$reps"); do
    lmp -in "$here/swell3d.lmp" -log "$work/log.lammps" -screen none -var data "$data" -var steps "$steps" \
      "${lmp_vars[@]}"
    read -r wall nsteps atoms cpu <<< "$(last_loop "$work/log.lammps")"
    grains=$(grains_of "$work/log.lammps")
    row lammps "$wall" "$nsteps" "$atoms" "$cpu" "$grains" "$rep"
  done
  if command -v yade > /dev/null; then
    for rep in $(seq 1 "$reps"); do
      line=$(yade -j1 -n -x "$here/swell3d_yade.py" data="$data" steps="$steps" "${yade_keys[@]}" 2>&1 | grep '^timed:') || {
        echo "run3d.sh: yade failed on $data" >&2; exit 1; }
      read -r grains cpu_s wall_s < <(awk '{ print $2, $7, $10 }' <<< "$line")
      row yade "$wall_s" "$steps" "$grains" "$(awk -v c="$cpu_s" -v w="$wall_s" 'BEGIN { print 100 * c / w }')" "$grains" "$rep"
    done
  fi
  if [[ -n ${DATA:-} ]]; then break; fi
done
