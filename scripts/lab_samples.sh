#!/usr/bin/env bash
# Writes the shipped data again the way laboratories export it, so every input
# style swelldem reads has a sample made from the shipped data (data/README.md):
#   OUT/compression/lab_export/     a manifest and one file per test, as a
#                                   testing machine writes it (metadata lines,
#                                   a names row and a units row, mm and N);
#   OUT/compression/synthetic_couscous_de.csv
#                                   the long file with ';', decimal commas and
#                                   German bracketed headers (read with --column);
#   OUT/oedometer/measured_F0.5N_de.csv
#                                   the measured curve with ';', decimal commas,
#                                   'Time (h)' and 'Δh/h0 [%]'.
# Only text is rearranged: every number keeps its digits (the extension in mm
# is the displacement in µm divided by 1000, written with 3 decimals; the time
# column is the displacement at a crosshead speed of 10 µm/s).
# Usage: bash scripts/lab_samples.sh [OUT]   (OUT defaults to data/)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/data}"
long="$root/data/compression/synthetic_couscous.csv"
measured="$root/data/oedometer/measured_F0.5N.csv"
export LC_ALL=C

mkdir -p "$out/compression/lab_export" "$out/oedometer"
rm -f "$out"/compression/lab_export/*.csv

# Manifest and per-test files. Long columns: test_id,w_percent,diameter_um,displacement_um,force_N
awk -F, -v dir="$out/compression/lab_export" '
  NR == 1 { print "test_id,w_percent,diameter_um,file" > (dir "/manifest.csv"); next }
  $1 != id {
    if (file != "") close(file)
    id = $1; file = dir "/" id ".csv"
    print id "," $2 "," $3 "," id ".csv" >> (dir "/manifest.csv")
    print "\"Specimen\",\"" id "\"" > file
    print "\"Method\",\"single-particle compression (synthetic, from data/compression/synthetic_couscous.csv)\"" >> file
    print "\"Crosshead speed\",\"10 um/s\"" >> file
    print "\"Diameter\",\"" $3 " um\"" >> file
    print "" >> file
    print "\"Time\",\"Extension\",\"Load\"" >> file
    print "\"(s)\",\"(mm)\",\"(N)\"" >> file
  }
  { printf "%.1f,%.3f,%s\n", $4 / 10, $4 / 1000, $5 >> file }
' "$long"

# The long file in a German spreadsheet's CSV: ';', decimal commas, bracketed units.
awk -F, '
  NR == 1 {
    print "Pr\303\274fung;Einzelkorn-Druckversuch (synthetisch, aus synthetic_couscous.csv)"
    print "Probe;Wassergehalt [%];Durchmesser [\302\265m];Weg [\302\265m];Kraft [N]"
    next
  }
  { for (i = 2; i <= 5; ++i) gsub(/\./, ",", $i); print $1 ";" $2 ";" $3 ";" $4 ";" $5 }
' "$long" > "$out/compression/synthetic_couscous_de.csv"

# The measured curve the same way. Columns: time_h,dh_h0_percent
awk -F, '
  NR == 1 {
    print "Versuch;\303\226dometer, F = 0,5 N (synthetisch, aus measured_F0.5N.csv)"
    print "Time (h);\316\224h/h0 [%]"
    next
  }
  { gsub(/\./, ",", $1); gsub(/\./, ",", $2); print $1 ";" $2 }
' "$measured" > "$out/oedometer/measured_F0.5N_de.csv"

# Raw machine records: the lab_export tests as a machine writes them when the
# piston starts above the particle. Per test, 5-20 readings of travel in air
# (1 um apart) before the shipped readings, a tare of -2..+2 mN on every
# reading, and load-cell noise of up to +-1.7 mN (sd 1 mN) on the readings in
# air, negative readings kept. The draws come from a Park-Miller generator
# written out here (the same numbers with any awk). Columns as lab_export.
mkdir -p "$out/compression/machine_raw"
rm -f "$out"/compression/machine_raw/*.csv
awk -F, -v dir="$out/compression/machine_raw" '
  function draw() { seed = (seed * 16807) % 2147483647; return seed / 2147483647 }
  BEGIN { seed = 20240611 }
  NR == 1 { print "test_id,w_percent,diameter_um,file" > (dir "/manifest.csv"); next }
  $1 != id {
    if (file != "") close(file)
    id = $1; file = dir "/" id ".csv"
    print id "," $2 "," $3 "," id ".csv" >> (dir "/manifest.csv")
    print "\"Specimen\",\"" id "\"" > file
    print "\"Method\",\"single-particle compression, raw record (synthetic, from data/compression/synthetic_couscous.csv)\"" >> file
    print "\"Crosshead speed\",\"10 um/s\"" >> file
    print "" >> file
    print "\"Time\",\"Extension\",\"Load\"" >> file
    print "\"(s)\",\"(mm)\",\"(N)\"" >> file
    n_air = 5 + int(draw() * 16); tare = (draw() - 0.5) * 0.004
    for (j = 0; j < n_air; ++j) {
      noise = (draw() + draw() + draw() - 1.5) * 0.002
      printf "%.1f,%.3f,%.5f\n", j / 10, j / 1000, tare + noise >> file
    }
  }
  { printf "%.1f,%.3f,%.5f\n", (n_air + $4) / 10, (n_air + $4) / 1000, $5 + tare >> file }
' "$long"

# The measured curve as an oedometer logger writes it: elapsed minutes, the
# sample height in mm (h0 = 20 mm, the last reading before the swelling
# start), 90 minutes under load before the humidity is switched on (the sample
# settling 0.01 mm), ';' and decimal commas. Compare it with --t0-h 1.5.
awk -F, '
  NR == 1 {
    print "Logger;Oedometer cell 1, F = 0,5 N (synthetic, from measured_F0.5N.csv)"
    print "Time (min);Height (mm)"
    for (i = 0; i < 6; ++i) { s = sprintf("%d;%.4f", 15 * i, 20.01 - 0.002 * i); gsub(/\./, ",", s); print s }
    next
  }
  { s = sprintf("%.1f;%.6f", 90 + 60 * $1, 20 * (1 + $2 / 100)); gsub(/\./, ",", s); print s }
' "$measured" > "$out/oedometer/logger_F0.5N.csv"
