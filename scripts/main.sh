#!/usr/bin/env bash
# Quick start, command 1: set-up, build the program alone (tests and benchmarks are built by
# scripts/test.sh), then the main job on the shipped data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
SWELLDEM_TARGETS=swelldem_cli bash scripts/build.sh
exec ./build/swelldem calibrate "$@"
