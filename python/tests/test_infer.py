"""swelldem.infer against `swelldem infer`: the same files bit for bit, the same refusals."""
import json

import numpy as np
import pytest

import swelldem
from conftest import set_args

# 24 particles, k0 alone inferred (tau fixed), the smallest budget the design takes (36 runs of 4
# packings): a few seconds.
INFER_SCENE = {"n_particles": 24, "width": 4e-3}
INFER = {"force": 0.2, "params": "k0", "tau_h": 5, "budget": 36, "noise_sd": 1e-3}
INFER_CLI = ["--force", 0.2, "--params", "k0", "--tau-h", 5, "--budget", 36, "--noise-sd", 1e-3]
FILES = ["posterior.csv", "compression_posterior.csv", "predictive.csv", "design.csv", "scene.toml"]


@pytest.fixture(scope="module")
def measured(data):
    return data / "oedometer" / "measured_F0.5N.csv"


@pytest.fixture(scope="module")
def runs(cli, compression, measured, tmp_path_factory):
    """The command's folder and --json, and the module's result with its folder and progress calls."""
    root = tmp_path_factory.mktemp("infer")
    p = cli("infer", "--compression", compression, "--measured", measured, *set_args(INFER_SCENE), *INFER_CLI,
            "--threads", 2, "--out", root / "cli", "--no-plot", "--json", "--quiet")
    calls = []
    r = swelldem.infer(compression=compression, measured=measured, set=INFER_SCENE, **INFER, threads=2,
                       out=root / "py", no_plot=True, progress=lambda d, n: calls.append((d, n)))
    return root, json.loads(p.stdout), r, calls


def _without_clock(summary):
    return {k: v for k, v in summary.items() if k not in ("date", "wall_s", "out", "files")}


def test_infer_summary_equals_cli_json(runs):
    root, want, r, _ = runs
    assert _without_clock(r["summary"]) == _without_clock(want)
    assert r["files"] == want["files"]
    written = json.loads((root / "py" / "infer.json").read_text())
    assert _without_clock(written) == _without_clock(want)


def test_infer_files_equal_cli_files_byte_for_byte(runs):
    root, _, _, _ = runs
    for name in FILES:
        assert (root / "py" / name).read_bytes() == (root / "cli" / name).read_bytes(), name


def test_infer_samples_are_posterior_csv(runs):
    root, want, r, _ = runs
    rows = (root / "cli" / "posterior.csv").read_text().splitlines()
    assert rows[0] == "chain,k0_Pa,beta_k,gamma_k,tau_s,mu,log_posterior"
    s = r["samples"]
    assert len(s["k0"]) == len(rows) - 1
    # posterior.csv holds 10 significant digits: the arrays written so are the file, cell for cell.
    written = [f"{c},{a:.10g},{b:.10g},{g:.10g},{t:.10g},{m:.10g},{lp:.10g}"
               for c, a, b, g, t, m, lp in zip(s["chain"], s["k0"], s["beta_k"], s["gamma_k"], s["tau"],
                                               s["mu"], s["log_posterior"])]
    assert written == rows[1:]
    # k0 alone moves; the others stay at the fit's values (infer.json's "fixed").
    assert np.all(s["beta_k"] == want["fixed"]["beta_k"]) and np.all(s["tau"] == 5 * 3600.0)
    assert np.mean(s["k0"]) == pytest.approx(want["posterior"]["k0"]["mean"], rel=1e-12)
    compression_rows = (root / "cli" / "compression_posterior.csv").read_text().splitlines()
    assert r["compression_samples"]["k0"].shape == (len(compression_rows) - 1,)


def test_infer_predictive_is_predictive_csv(runs):
    root, _, r, _ = runs
    rows = (root / "cli" / "predictive.csv").read_text().splitlines()[1:]
    (band,) = r["predictive"]
    assert band["force"] == 0.2
    written = [f"0,{band['force']:g},{x:.6g},{m:.6g},{lo:.6g},{hi:.6g},{sd:.6g}"
               for x, m, lo, hi, sd in zip(band["x"], band["mean"], band["lo"], band["hi"], band["sd"])]
    assert written == rows
    assert np.all(band["lo"] <= band["mean"]) and np.all(band["mean"] <= band["hi"])


def test_infer_progress_counts_every_dem_run(runs):
    _, want, _, calls = runs
    ends = [d for d, n in calls if d == n]  # the last call of each batch
    assert sum(ends) == want["dem_runs"] == 36
    assert all(1 <= d <= n for d, n in calls)


def _cli_refusal(cli, *args):
    p = cli("infer", *args, "--quiet", "--no-plot", check=False)
    assert p.returncode == 2, p.stderr
    return p.stderr


def _module_refusal(**options):
    with pytest.raises(swelldem.InputError) as e:
        swelldem.infer(**options)
    return e.value.message


@pytest.mark.parametrize("case", ["pairs", "budget", "parameter", "repeated"])
def test_infer_refuses_as_the_cli(cli, compression, measured, tmp_path, case):
    """Each refusal comes before any DEM run, with the command's message (which exits 2)."""
    base = dict(compression=compression, set=INFER_SCENE, out=tmp_path / "py", no_plot=True, threads=1)
    cli_base = ["--compression", compression, *set_args(INFER_SCENE), "--out", tmp_path / "cli"]
    if case == "pairs":
        got = _module_refusal(**base, measured=[measured, measured], force=0.2, params="k0", tau_h=5)
        want = _cli_refusal(cli, *cli_base, "--measured", measured, "--measured", measured, "--force", 0.2,
                            "--params", "k0", "--tau-h", 5)
        assert "2 --measured file(s) but 1 --force value(s)" in got
    elif case == "budget":
        got = _module_refusal(**base, measured=[(measured, 0.2), (measured, 0.5)], params="k0,gamma_k", tau_h=5,
                              budget=50)
        want = _cli_refusal(cli, *cli_base, "--measured", measured, "--force", 0.2, "--measured", measured,
                            "--force", 0.5, "--params", "k0,gamma_k", "--tau-h", 5, "--budget", 50)
        assert "--budget" in got and "2 curve(s)" in got
    else:
        params = "k0,phi" if case == "parameter" else "k0,k0"
        got = _module_refusal(**base, measured=measured, force=0.2, params=params, tau_h=5)
        want = _cli_refusal(cli, *cli_base, "--measured", measured, "--force", 0.2, "--params", params,
                            "--tau-h", 5)
        assert "--params" in got
    assert want.strip() == f"swelldem: input error: {got}"
    assert not (tmp_path / "py").exists()


def test_infer_refuses_option_values():
    with pytest.raises(swelldem.InputError, match="--budget"):
        swelldem.infer(measured="m.csv", force=0.2, budget=0)
    with pytest.raises(swelldem.InputError, match="--force"):
        swelldem.infer(measured="m.csv", force=-1)
    with pytest.raises(swelldem.InputError, match="force"):
        swelldem.infer(measured=[("m.csv", 0.2)], force=0.2)
