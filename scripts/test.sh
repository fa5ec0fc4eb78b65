#!/usr/bin/env bash
# Quick start, command 2: set-up, build, then the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j "${SWELLDEM_JOBS:-$(nproc)}" "$@"
