"""swelldem.simulate against `swelldem simulate --out`: the curve bit for bit, the summary."""
import json
import threading
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import swelldem
from conftest import SMALL_SCENE, set_args

# summary.json's keys that say how long the run took, not what it computed.
TIMING = {"wall_s", "particle_steps_per_s"}


def read_curve_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: table[:, i] for i, name in enumerate(header)}


@pytest.fixture(scope="module")
def cli_run(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "sim"
    cli("simulate", *set_args(SMALL_SCENE), "--out", out, "--no-plot", "--quiet")
    return read_curve_csv(out / "curve.csv"), json.loads((out / "summary.json").read_text())


def without_timing(summary):
    return {k: v for k, v in summary.items() if k not in TIMING}


def test_curve_equals_cli_curve_csv_bit_for_bit(cli_run):
    curve, _ = cli_run
    r = swelldem.simulate(set=SMALL_SCENE)
    assert list(r["curve"]) == list(curve)
    for name, column in curve.items():
        assert r["curve"][name].dtype.kind in "if"
        assert np.array_equal(r["curve"][name], column), name  # exact: no tolerance
    assert len(r["curve"]["x"]) == SMALL_SCENE["curve_points"] + 1


def test_summary_equals_cli_summary(cli_run):
    _, summary = cli_run
    r = swelldem.simulate(set=SMALL_SCENE)
    assert without_timing(r["summary"]) == without_timing(summary)


def test_scene_object_and_set_list_give_the_same_run(cli_run):
    curve, _ = cli_run
    scene = swelldem.Scene(set=SMALL_SCENE)
    a = swelldem.simulate(scene)
    b = swelldem.simulate(set=[f"{k}={v}" for k, v in SMALL_SCENE.items()])
    assert np.array_equal(a["curve"]["dh_h0"], curve["dh_h0"])
    assert np.array_equal(b["curve"]["dh_h0"], curve["dh_h0"])


def test_force_and_threads(cli, tmp_path):
    # Two engine threads on twenty particles only cost (they wait on each other at every step):
    # a short swelling phase.
    scene = dict(SMALL_SCENE, steps=300, curve_points=3)
    out = tmp_path / "f"
    cli("simulate", *set_args(scene), "--force", 0.8, "--threads", 2, "--out", out, "--no-plot", "--quiet")
    r = swelldem.simulate(set=scene, force=0.8, threads=2)
    assert r["summary"]["force"] == 0.8
    assert np.array_equal(r["curve"]["dh_h0"], read_curve_csv(out / "curve.csv")["dh_h0"])


def test_progress_is_called_with_phase_and_fraction():
    calls = []
    swelldem.simulate(set=SMALL_SCENE, progress=lambda phase, fraction: calls.append((phase, fraction)))
    assert calls
    assert all(isinstance(p, str) and 0.0 <= f <= 1.0 for p, f in calls)
    assert "swelling" in {p for p, _ in calls}


def test_two_threads_run_two_simulations_at_once(cli_run):
    """The GIL is released: two Python threads each run a simulation; both give the serial bits."""
    curve, _ = cli_run
    other = dict(SMALL_SCENE, seed=7)
    serial_other = swelldem.simulate(set=other)["curve"]["dh_h0"]
    results = {}

    def run(name, scene):
        results[name] = swelldem.simulate(set=scene)["curve"]["dh_h0"]

    threads = [threading.Thread(target=run, args=("a", SMALL_SCENE)), threading.Thread(target=run, args=("b", other))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results["a"], curve["dh_h0"])
    assert np.array_equal(results["b"], serial_other)
    assert not np.array_equal(results["a"], results["b"])


def test_nothing_printed_on_stdout(capfd):
    swelldem.simulate(set=SMALL_SCENE)
    swelldem.fit(swelldem.data_dir() + "/compression/synthetic_couscous.csv")
    assert capfd.readouterr().out == ""


def test_a_guard_stop_is_a_numerical_error_with_the_curve():
    # A time step far above the stable one: the run blows up and a guard stops it.
    with pytest.raises(swelldem.NumericalError) as e:
        swelldem.simulate(set=dict(SMALL_SCENE, dt=1e-3))
    assert "stopped" in e.value.message
    assert e.value.result["summary"]["complete"] is False


# A 3D cell of 150 spheres in the 16 mm cylinder and a 2D layer of 20, 2000 swelling steps, a
# snapshot every 1000: each well under a second.
SNAPSHOT_SCENES = {3: {"dimension": 3, "n_particles": 150, "steps": 2000, "curve_points": 4},
                   2: {"n_particles": 20, "steps": 2000, "curve_points": 4}}


def read_vtp(path):
    """A .vtp file of the CLI, read by the standard library's XML parser: points and point data."""
    piece = ET.parse(path).getroot().find("PolyData/Piece")
    values = lambda a: np.array(a.text.split(), dtype=float)
    points = values(piece.find("Points/DataArray")).reshape(-1, 3)
    data = {}
    for a in piece.find("PointData"):
        v = values(a)
        components = int(a.get("NumberOfComponents", "1"))
        data[a.get("Name")] = v.reshape(-1, components) if components > 1 else v
    return points, data


def close(a, b):
    """Equal to the 9 significant digits the VTK files print."""
    return np.allclose(a, b, rtol=1e-8, atol=1e-300)


@pytest.mark.parametrize("dimension", [3, 2])
def test_snapshots_are_the_cli_vtk_frames(cli, tmp_path, dimension):
    scene = SNAPSHOT_SCENES[dimension]
    out = tmp_path / "vtk"
    cli("simulate", *set_args(scene), "--vtk-every", 1000, "--out", out, "--no-plot", "--quiet")
    r = swelldem.simulate(set=scene, snapshot_every=1000)
    assert [s["step"] for s in r["snapshots"]] == [0, 1000, 2000]
    three_d = {"z", "vz", "fz", "omega_x", "omega_y"}
    for s in r["snapshots"]:
        p = s["particles"]
        assert three_d <= set(p) if dimension == 3 else not three_d & set(p)
        points, data = read_vtp(out / "vtk" / f"particles_{s['step']:09d}.vtp")
        zero = np.zeros_like(p["x"])
        assert close(points, np.column_stack([p["x"], p["y"], p.get("z", zero)]))
        assert close(data["radius"], p["r"]) and close(data["stiffness"], p["k"])
        assert close(data["velocity"], np.column_stack([p["vx"], p["vy"], p.get("vz", zero)]))
        if dimension == 3:  # the vectors whole
            assert close(data["force"], np.column_stack([p["fx"], p["fy"], p["fz"]]))
            assert close(data["omega"], np.column_stack([p["omega_x"], p["omega_y"], p["omega"]]))
        else:  # the force's magnitude, the spin about z
            assert close(data["force"], np.hypot(p["fx"], p["fy"]))
            assert close(data["omega"], p["omega"])
    # The last frame is the curve's last point (the run ends at step 2000).
    assert r["snapshots"][-1]["x"] == r["curve"]["x"][-1]
    assert r["snapshots"][-1]["plate_height"] == r["curve"]["h"][-1]


def test_3d_snapshots_swell_by_eq1_inside_the_cylinder():
    scene = SNAPSHOT_SCENES[3]
    r = swelldem.simulate(set=scene, snapshot_every=1000)
    first, last = r["snapshots"][0]["particles"], r["snapshots"][-1]["particles"]
    x = r["snapshots"][-1]["x"]
    assert np.allclose(last["r"] / first["r"], np.cbrt(1.0 + x), rtol=1e-12)  # eq. 1, alpha_r = 1
    R = 0.5 * r["summary"]["scene"]["width"]
    rho = np.hypot(last["x"] - R, last["z"] - R)  # from the axis x = z = width/2
    allowed = r["curve"]["max_overlap_ratio"][-1] * last["r"] + 1e-15
    assert np.all(rho + last["r"] - R <= allowed)
    assert np.all(last["r"] - last["y"] <= allowed)  # above the floor y = 0
    assert np.all(last["y"] + last["r"] - r["snapshots"][-1]["plate_height"] <= allowed)
    assert np.ptp(last["z"]) > R  # the spheres fill the cylinder's depth


def test_snapshot_every_is_checked():
    with pytest.raises(swelldem.InputError, match="snapshot_every"):
        swelldem.simulate(set=SMALL_SCENE, snapshot_every=-1)
    assert "snapshots" not in swelldem.simulate(set=SMALL_SCENE)
