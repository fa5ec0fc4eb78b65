"""swelldem.prepare and swelldem.calibrate against `swelldem prepare` and `swelldem calibrate`."""
import json

import numpy as np
import pytest

import swelldem
from conftest import SMALL_SCENE, set_args

# Two tiny members: the ensemble path (draws, band) at the cost of two short runs.
CALIBRATE_SCENE = {"n_particles": 24, "width": 4e-3}
CALIBRATE_CLI = ["--force", 0.2, "--tau-h", 5, "--members", 2]
CALIBRATE = {"force": 0.2, "tau_h": 5, "members": 2}


def test_prepare_equals_cli_files_and_swells_as_simulate(cli, tmp_path):
    cli("prepare", *set_args(SMALL_SCENE), "--count", 2, "--threads", 2, "--out", tmp_path / "cli", "--quiet")
    r = swelldem.prepare(set=SMALL_SCENE, count=2, threads=2)
    assert [p["seed"] for p in r["packings"]] == [1, 2]
    for p in r["packings"]:
        assert p["complete"]
        assert p["text"] == (tmp_path / "cli" / p["file"]).read_text()
    cli_summary = json.loads((tmp_path / "cli" / "prepare.json").read_text())
    assert r["summary"]["packings"] == cli_summary["packings"]
    packing = tmp_path / "cli" / r["packings"][0]["file"]
    a = swelldem.simulate(packing=packing)
    out = tmp_path / "sim"
    cli("simulate", "--packing", packing, "--out", out, "--no-plot", "--quiet")
    assert np.array_equal(a["curve"]["dh_h0"], np.loadtxt(out / "curve.csv", delimiter=",", skiprows=1)[:, 4])


def test_prepare_writes_the_cli_folder(tmp_path):
    swelldem.prepare(set=SMALL_SCENE, count=1, out=tmp_path / "p", threads=1)
    assert sorted(f.name for f in (tmp_path / "p").iterdir()) == [".swelldem-files", "packing_1.json", "prepare.json"]


def test_prepare_progress_counts_packings():
    calls = []
    swelldem.prepare(set=SMALL_SCENE, count=2, threads=1, progress=lambda d, n: calls.append((d, n)))
    assert calls == [(1, 2), (2, 2)]


@pytest.fixture(scope="module")
def cli_calibration(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cal") / "c"
    p = cli("calibrate", *set_args(CALIBRATE_SCENE), *CALIBRATE_CLI, "--threads", 2, "--out", out, "--no-plot",
            "--json", "--quiet")
    return out, json.loads(p.stdout)


def test_calibrate_equals_cli(cli_calibration):
    out, want = cli_calibration
    r = swelldem.calibrate(set=CALIBRATE_SCENE, **CALIBRATE, threads=2)
    got = r["summary"]
    for key in ("date", "wall_s"):
        got.pop(key), want.pop(key)
    for key in ("out", "files"):
        want.pop(key)
    assert got == want
    # band.csv holds 10 significant digits: the arrays written so are the file, cell for cell.
    with open(out / "band.csv") as f:
        rows = [line.strip().split(",") for line in f]
    header, cells = rows[0], rows[1:]
    for name in ("x", "mean", "sd", "lo", "hi"):
        column = [row[header.index(name)] for row in cells]
        assert [f"{v:.10g}" for v in r["band"][name]] == column, name
    assert len(r["members"]) == 2
    assert all(m["complete"] and len(m["x"]) == len(m["dh_h0"]) for m in r["members"])


def test_calibrate_progress_and_out(tmp_path):
    calls = []
    r = swelldem.calibrate(set=CALIBRATE_SCENE, **CALIBRATE, threads=1, out=tmp_path / "c", no_plot=True,
                           progress=lambda d, n: calls.append((d, n)))
    assert calls == [(1, 2), (2, 2)]
    assert "calibrate.json" in r["files"]
    assert json.loads((tmp_path / "c" / "calibrate.json").read_text())["fit"] == r["summary"]["fit"]
