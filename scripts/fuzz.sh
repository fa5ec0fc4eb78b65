#!/usr/bin/env bash
# Builds the libFuzzer targets in build-fuzz/ (clang++, AddressSanitizer and
# UndefinedBehaviorSanitizer) and runs each for SECONDS (default 60) on a
# corpus seeded with the shipped files. Not part of CI.
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]
#   TARGET: compression_csv measured_csv scene_toml packing_json number
# A finding is written to build-fuzz/crash-<target>-*; rerun it with
#   build-fuzz/tests/fuzz/fuzz_<target> FILE
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(compression_csv measured_csv scene_toml packing_json number)
SWELLDEM_FUZZ=1 bash scripts/setup.sh

cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release -DSWELLDEM_FUZZ=ON \
  -DSWELLDEM_BUILD_TESTS=OFF -DSWELLDEM_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j "${SWELLDEM_JOBS:-$(nproc)}" --target "${targets[@]/#/fuzz_}" packing_seed

# seed TARGET FILE...: each file whole and its first 2000 bytes.
seed() {
  local dir="build-fuzz/corpus/$1"
  shift
  mkdir -p "$dir"
  for f in "$@"; do
    cp "$f" "$dir/"
    head -c 2000 "$f" >"$dir/head_$(basename "$f")"
  done
}
lab=data/compression/lab_export
seed compression_csv data/compression/synthetic_couscous.csv data/compression/synthetic_couscous_de.csv \
  $lab/manifest.csv $lab/w4.05_01.csv
# A manifest naming the three test files the target copies beside its input.
grep -E '^(test_id|w4.05_01|w7.89_06|w18.1_10),' $lab/manifest.csv >build-fuzz/corpus/compression_csv/manifest3.csv
seed measured_csv data/oedometer/measured_F0.5N.csv data/oedometer/measured_F0.5N_de.csv
seed scene_toml data/scenes/oedometer.toml
# Packings are prepared here (6 and 40 particles): a stored one would go stale with the scene keys.
build-fuzz/tests/fuzz/packing_seed build-fuzz/packing_6.json 6
build-fuzz/tests/fuzz/packing_seed build-fuzz/packing_40.json 40
seed packing_json build-fuzz/packing_6.json build-fuzz/packing_40.json
# Numbers as users write them, and the texts that overflow, underflow or wrap.
mkdir -p build-fuzz/corpus/number
i=0
for n in 0.5 1e30 1e308 1e-400 -1 010 0x10 9223372036854775808 18446744073709551616 +5 nan inf 1.5e; do
  printf '%s' "$n" >"build-fuzz/corpus/number/n$((i++))"
done

status=0
for t in "${targets[@]}"; do
  dict=tests/fuzz/csv.dict max_len=8192
  [[ $t == scene_toml ]] && dict=tests/fuzz/toml.dict
  [[ $t == packing_json ]] && dict=tests/fuzz/json.dict max_len=32768
  log="build-fuzz/fuzz-$t.log"
  echo "fuzz: $t for $seconds s (log: $log)"
  if ! "build-fuzz/tests/fuzz/fuzz_$t" "build-fuzz/corpus/$t" -dict="$dict" -max_total_time="$seconds" \
    -max_len="$max_len" -timeout=10 -artifact_prefix="build-fuzz/crash-$t-" -print_final_stats=1 >"$log" 2>&1; then
    echo "fuzz: $t stopped on a finding"
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::new_units_added|ERROR|SUMMARY|Test unit written|InputError without" \
    "$log" || true
done
exit $status
