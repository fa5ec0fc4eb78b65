#!/usr/bin/env bash
# Installs every Debian package that swelldem's build, tests and plots need.
# Safe to run twice: packages already present are not touched.
# SWELLDEM_MPI=ON (or the argument --mpi) adds Open MPI for the MPI build (cmake -DSWELLDEM_MPI=ON).
set -euo pipefail
mpi=${SWELLDEM_MPI:-OFF}
if [[ ${1:-} == --mpi ]]; then mpi=ON; fi

packages=(
  g++ cmake make pkg-config
  libceres-dev libeigen3-dev libgoogle-glog-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev libtomlplusplus-dev libfccp-dev
  libgtest-dev libgmock-dev libssl-dev libboost-dev
  libxml2-dev  # tests only: the VTK files read back by a parser of their own
  gnuplot-nox
  # The Python module (python/, for Debian's /usr/bin/python3), its tests and the plotting example.
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
if [[ $mpi == ON ]]; then packages+=(libopenmpi-dev openmpi-bin); fi
# Only for fuzzing (scripts/fuzz.sh, not CI): clang with libFuzzer.
if [[ "${SWELLDEM_FUZZ:-0}" == 1 ]]; then packages+=(clang); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
