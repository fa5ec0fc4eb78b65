#!/usr/bin/env bash
# Quick start, command 1: set-up, build, then the main job on the shipped data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
exec ./build/swelldem calibrate "$@"
