"""swelldem.model1d against `swelldem model1d --json` and its --out curve."""
import numpy as np
import pytest

import swelldem


def test_summary_and_curve_equal_cli(cli, cli_json, tmp_path):
    out = tmp_path / "curve.csv"
    cli("model1d", "--K0", 2.0, "--gamma", 8, "--beta", 0.05, "--points", 51, "--out", out)
    want = cli_json("model1d", "--K0", 2.0, "--gamma", 8, "--beta", 0.05, "--json")
    r = swelldem.model1d(K0=2.0, gamma=8, beta=0.05, points=51)
    assert r["summary"] == want
    with open(out) as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    assert list(r["curve"]) == header
    for i, name in enumerate(header):
        assert np.array_equal(r["curve"][name], table[:, i]), name


def test_eq6_closed_form_at_zero():
    r = swelldem.model1d(points=11)
    assert r["curve"]["x"][0] == 0.0
    assert r["curve"]["eps_n"][0] == pytest.approx(0.0, abs=1e-15)
    assert len(r["curve"]["x"]) == 11 and r["curve"]["x"][-1] == pytest.approx(0.5)


def test_out_of_range_is_an_input_error():
    with pytest.raises(swelldem.InputError, match="--beta"):
        swelldem.model1d(beta=1.5)
