#!/usr/bin/env bash
# Configures and builds swelldem into build/ (Release). Extra arguments go to cmake.
# SWELLDEM_WERROR=ON turns warnings into errors (CI does this).
# SWELLDEM_MPI=ON builds the MPI variant into build-mpi/ (after `SWELLDEM_MPI=ON bash scripts/setup.sh`).
# SWELLDEM_TARGETS builds only the targets named (space-separated) instead of all.
# SWELLDEM_UNITY_BUILD=OFF compiles every unit by itself (default ON: the library's and the command
# line's units in batches, about half the CPU time of a build from scratch; src/dem unit by unit).
# Tests, benchmarks and the Python module are configured ON unless the arguments say otherwise
# (scripts/main.sh turns them off; a later build.sh turns them on again in the same build/).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${SWELLDEM_JOBS:-$(nproc)}
mpi=${SWELLDEM_MPI:-OFF}
dir=build
if [[ $mpi == ON ]]; then dir=build-mpi; fi
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DSWELLDEM_WERROR="${SWELLDEM_WERROR:-OFF}" -DSWELLDEM_MPI="$mpi" \
  -DSWELLDEM_BUILD_TESTS=ON -DSWELLDEM_BUILD_BENCH=ON -DSWELLDEM_PYTHON="${SWELLDEM_PYTHON:-ON}" \
  -DSWELLDEM_UNITY_BUILD="${SWELLDEM_UNITY_BUILD:-ON}" "$@" >/dev/null
targets=()
for t in ${SWELLDEM_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$dir" -j "$jobs" "${targets[@]}"
