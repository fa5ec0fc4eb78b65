#!/usr/bin/env bash
# Configures and builds swelldem into build/ (Release). Extra arguments go to cmake.
# SWELLDEM_WERROR=ON turns warnings into errors (CI does this).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${SWELLDEM_JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSWELLDEM_WERROR="${SWELLDEM_WERROR:-OFF}" "$@" >/dev/null
cmake --build build -j "$jobs"
