#!/usr/bin/env bash
# Quick start, command 1: set-up, build the program alone, then the main job on the shipped data.
# Only what the program needs is installed and configured: no tests, benchmarks or Python module
# (scripts/test.sh installs and builds those into the same build/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --main
SWELLDEM_TARGETS=swelldem_cli bash scripts/build.sh \
  -DSWELLDEM_BUILD_TESTS=OFF -DSWELLDEM_BUILD_BENCH=OFF -DSWELLDEM_PYTHON=OFF
exec ./build/swelldem calibrate "$@"
