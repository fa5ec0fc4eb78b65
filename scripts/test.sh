#!/usr/bin/env bash
# Quick start, command 2: set-up, build, then the test suite with ctest: labels `unit` and `stress`
# (the full stress set, label `stress_full`, takes minutes: cd build && ctest -L stress_full).
# The Python module's tests (pytest, python/tests) run as the ctest test python_module (label unit).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
# The Python module's pytest run is one ctest test (python_module): it must be there, so that a
# build that silently left the module out (pybind11 not found) fails here instead of passing.
if [[ ${SWELLDEM_PYTHON:-ON} != OFF ]] && ! ctest -N -R '^python_module$' | grep -q 'Total Tests: 1'; then
  echo "test: the Python module was not built (pybind11 missing? run scripts/setup.sh)" >&2
  exit 1
fi
ctest --output-on-failure -j "${SWELLDEM_JOBS:-$(nproc)}" -LE stress_full "$@"
