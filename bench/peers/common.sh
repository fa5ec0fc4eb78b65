# Sourced by the peers' scripts: one thread for every code, Debian's lammps installed when `lmp` is
# missing (needs root), and a scratch folder $work removed on exit. $1: the calling script's name.
export OMP_NUM_THREADS=1
if ! command -v lmp > /dev/null; then
  echo "$1: installing Debian's lammps" >&2
  apt-get install -y lammps > /dev/null
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
