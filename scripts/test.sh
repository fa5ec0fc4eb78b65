#!/usr/bin/env bash
# Quick start, command 2: set-up, build, then the test suite with ctest: labels `unit` and `stress`
# (the full stress set, label `stress_full`, takes minutes: cd build && ctest -L stress_full).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j "${SWELLDEM_JOBS:-$(nproc)}" -LE stress_full "$@"
