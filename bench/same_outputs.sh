#!/usr/bin/env bash
# Are two swelldem binaries' results the same? Runs fit, simulate, calibrate, sweep and prepare on
# the shipped data with each binary and compares every file they write, byte for byte, except the
# run facts (when and how long a run took, where it wrote): in JSON files the keys date, wall_s,
# cpu_s, seconds, particle_steps_per_s and out are left out of the comparison, in report.md the
# lines that state them. Every input is named explicitly from this tree's data/, so that both
# binaries read the same files under the same names.
#   bash bench/same_outputs.sh BEFORE_BINARY AFTER_BINARY [WORK_FOLDER]
# Exit 0 when every file matches; prints each file that differs. About 2 minutes of CPU per binary.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
before="$(realpath "$1")"
after="$(realpath "$2")"
work="${3:-$(mktemp -d)}"
mkdir -p "$work"
data="$root/data"
scene="$data/scenes/oedometer.toml"
small=(--set n_particles=60 --set width=4e-3)

# run NAME ARGS...: the command line for each binary, its stdout kept beside the folder it writes.
run() {
  local name=$1
  shift
  for side in before after; do
    local bin=$before
    [[ $side == after ]] && bin=$after
    (cd "$work" && "$bin" "$@" --out "$side/$name" >"$side.$name.stdout" 2>/dev/null) || echo "$side: '$name' exit $?" >>"$work/$side.exits"
  done
}

rm -rf "$work/before" "$work/after" "$work"/*.stdout "$work"/*.exits
mkdir -p "$work/before" "$work/after"
for set in synthetic_couscous.csv synthetic_wide_range.csv lab_export/manifest.csv; do
  tag=${set%%.csv}
  tag=${tag//\//_}
  run "fit_$tag" fit "$data/compression/$set" --json
  run "fit_${tag}_fixed" fit "$data/compression/$set" --json --beta fixed --accept-lack-of-fit
  run "fit_${tag}_global" fit "$data/compression/$set" --json --mode global --loss huber --accept-lack-of-fit
  run "fit_${tag}_fix" fit "$data/compression/$set" --json --fix gamma_k=12 --brittle exclude --accept-lack-of-fit
done
run fit_wide_free fit "$data/compression/synthetic_wide_range.csv" --json --beta free
run simulate simulate --config "$scene" --json --quiet
run simulate_small_rate simulate --config "$scene" "${small[@]}" --set steps=20000 --json --quiet
run simulate_small_qs simulate --config "$scene" "${small[@]}" --set driver=quasi_static --set mu=0.3 --json --quiet
shipped=(--compression "$data/compression/synthetic_couscous.csv" --measured "$data/oedometer/measured_F0.5N.csv"
  --config "$scene")
run calibrate calibrate "${shipped[@]}" --json --quiet --threads 2
run calibrate_small calibrate "${shipped[@]}" --json --quiet --members 4 --threads 2 "${small[@]}" --force 0.2 --tau-h 6
run sweep sweep --config "$scene" --forces 0.05 0.5 5 --json --quiet --threads 2
run prepare prepare --config "$scene" --count 2 --json --quiet --threads 2

python3 - "$work" <<'PY'
import json, pathlib, re, sys
work = pathlib.Path(sys.argv[1])
facts = {"date", "wall_s", "cpu_s", "seconds", "particle_steps_per_s", "out"}
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in facts}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
def same(a, b, name):
    if a == b:
        return True
    if name.endswith(".json") or name.endswith(".stdout"):
        try:
            return strip(json.loads(a)) == strip(json.loads(b))
        except ValueError:
            return False
    if name.endswith("report.md"):
        drop = re.compile(rb"^.*(UTC|wall|[0-9] s CPU).*$", re.M)
        return drop.sub(b"", a) == drop.sub(b"", b)
    return False
bad = 0
files = 0
def exits(side):
    f = work / f"{side}.exits"
    return {l.split(": ", 1)[1] for l in f.read_text().splitlines()} if f.exists() else set()
for e in sorted(exits("before") | exits("after")):
    print(("  (both) " if e in exits("before") and e in exits("after") else "differs: ") + e)
    bad += e not in exits("before") or e not in exits("after")
for f in sorted((work / "before").rglob("*")) + sorted(work.glob("before.*.stdout")):
    if f.is_dir():
        continue
    rel = f.relative_to(work / "before") if f.is_relative_to(work / "before") else None
    g = (work / "after" / rel) if rel else work / f.name.replace("before.", "after.", 1)
    files += 1
    if not g.exists():
        print(f"missing after: {g.relative_to(work)}"); bad += 1
    elif not same(f.read_bytes(), g.read_bytes(), f.name):
        print(f"differs: {f.relative_to(work)}"); bad += 1
extra = [g for g in (work / "after").rglob("*") if g.is_file() and not (work / "before" / g.relative_to(work / "after")).exists()]
for g in extra:
    print(f"only after: {g.relative_to(work)}"); bad += 1
print(f"{files} files compared, {bad} differ ({work})")
sys.exit(1 if bad else 0)
PY
