#!/usr/bin/env bash
# The 3D cell's seed mean against LAMMPS: the same packings, the same swelling, the end of swelling.
#   bash bench/peers/cross3d.sh [seeds] [steps] [grains]     (defaults: 8 seeds, 100 000 steps, 1 000)
# For each seed 1..seeds, dem_bench prepares swelldem's loaded 3D packing (16 mm cylinder, F = 0.5 N)
# and writes it as a LAMMPS data file and a swelldem packing file. Both codes then swell it by
# eq. 1 with x from eq. 3 over `steps` steps (x = 0.495 at the end) with the physics LAMMPS has:
# no softening (beta_k = 1), Hertz-Mindlin, friction 0.8, restitution 0.5, at swelldem's first
# swelling time step (LAMMPS keeps it fixed; swelldem adapts its own). LAMMPS: swell3d.lmp (its
# plate a layer of spheres placed above the highest grain and settled under F for 2 000 steps);
# swelldem: `simulate --packing` with the rate driver (its plate a wall; Cundall's local damping of
# the packing's scene, which LAMMPS does not have). Printed: dh/h0 at the end of swelling of each
# seed and code (both over swelldem's h0, the packing's height), the seed means, and the
# difference of swelldem's from each peer's with its standard error (paired by seed and unpaired),
# so the difference can be read against the seed scatter. With Debian's yade installed, YADE too
# (swell3d_yade.py on the same data file: its plate a flat wall under F, as swelldem's, Cundall's
# local damping 0.3 as swelldem's default, radii updated every 10 steps).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bench=${DEM_BENCH:-$root/build/bench/dem_bench}
swelldem=${SWELLDEM:-$root/build/swelldem}
seeds=${1:-8}
steps=${2:-100000}
grains=${3:-1000}
for exe in "$bench" "$swelldem"; do
  [[ -x $exe ]] || { echo "cross3d.sh: $exe not found: build the project first (cmake --build build)" >&2; exit 1; }
done
# shellcheck source=bench/peers/common.sh
source "$here/common.sh" cross3d.sh

echo "3D cell, $grains grains, F = 0.5 N, no softening, $steps swelling steps: dh/h0 at the end of swelling"
yade=$(command -v yade || true)
printf '%-5s %10s %10s %10s\n' seed LAMMPS swelldem YADE
rows=()
for seed in $(seq 1 "$seeds"); do
  info=$("$bench" lammps_data "$work/cell.data" 3 "$grains" "$work/cell.json" "$seed")
  field() { awk -v k="$1" '{ for (i = 1; i < NF; ++i) if ($i == k) print $(i + 1) }' <<< "$info"; }
  lmp -in "$here/swell3d.lmp" -log "$work/log.lammps" -screen none -var data "$work/cell.data" -var steps "$steps" \
    -var schedule "$steps" -var dt "$(field dt)" -var force "$(field force)" -var k0 "$(field k0)" \
    -var diameter "$(field diameter)"
  # dh: the rise of the plate layer's centre over the swelling; h0: the packing's (swelldem's plate
  # height; LAMMPS's layer of spheres lets the top grains nestle between its spheres, so its own
  # height is not the same measure).
  lm=$(awk -v h0="$(field plate_y)" '/^plate centre after the settle:/ { z0 = $6 } /^timed:/ { z1 = $(NF - 1) }
            END { printf "%.6f", (z1 - z0) / h0 }' "$work/log.lammps")
  "$swelldem" simulate --packing "$work/cell.json" --set beta_k=1 --set driver=rate --set steps="$steps" \
    --no-plot --quiet --out "$work/sw_$seed" > /dev/null
  sw=$(/usr/bin/python3 -c "import json,sys; print('%.6f' % json.load(open(sys.argv[1]))['final_dh_h0'])" \
    "$work/sw_$seed/summary.json")
  yd=nan
  if [[ -n $yade ]]; then
    line=$("$yade" -j1 -n -x "$here/swell3d_yade.py" data="$work/cell.data" steps="$steps" dt="$(field dt)" \
      force="$(field force)" k0="$(field k0)" diameter="$(field diameter)" 2>&1 | grep -E '^(plate after the settle|timed):') || {
      echo "cross3d.sh: yade failed on seed $seed" >&2; exit 1; }
    yd=$(awk -v h0="$(field plate_y)" '/^plate after the settle:/ { z0 = $5 } /^timed:/ {
           for (i = 1; i < NF; ++i) if ($i == "swelling:") z1 = $(i + 1) } END { printf "%.6f", (z1 - z0) / h0 }' <<< "$line")
  fi
  awk -v s="$seed" -v a="$lm" -v b="$sw" -v c="$yd" 'BEGIN {
    printf "%-5s %10.5f %10.5f %10s\n", s, a, b, c == "nan" ? "-" : sprintf("%.5f", c) }'
  rows+=("$lm $sw $yd")
done
# The difference of swelldem (column 2) from the peer in column `col`.
compare() {
  printf '%s\n' "${rows[@]}" | awk -v col="$1" -v name="$2" '{ a[NR] = $col; b[NR] = $2 } END {
    n = NR; for (i = 1; i <= n; ++i) { ma += a[i] / n; mb += b[i] / n; md += (b[i] - a[i]) / n }
    for (i = 1; i <= n; ++i) { va += (a[i] - ma)^2 / (n - 1); vb += (b[i] - mb)^2 / (n - 1); vd += (b[i] - a[i] - md)^2 / (n - 1) }
    printf "%-8s mean %.5f (sd %.5f), swelldem %.5f (sd %.5f): swelldem - %s %+.5f, standard error %.5f paired (z = %.2f), %.5f unpaired (z = %.2f)\n",
           name, ma, sqrt(va), mb, sqrt(vb), name, md, sqrt(vd / n), md / sqrt(vd / n), sqrt(va / n + vb / n), md / sqrt(va / n + vb / n) }'
}
compare 1 LAMMPS
if [[ -n $yade ]]; then compare 3 YADE; fi
