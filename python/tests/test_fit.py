"""swelldem.fit against `swelldem fit --json`, from a file and from columns in memory."""
import csv

import numpy as np
import pytest

import swelldem


def test_fit_equals_cli_json(cli_json, compression):
    assert swelldem.fit(compression) == cli_json("fit", compression, "--json")


def test_fit_options_equal_cli_options(cli_json, data):
    wide = data / "compression" / "synthetic_wide_range.csv"
    got = swelldem.fit(wide, window_um=20, beta="free", weights="uniform", loss="huber", starts=2)
    want = cli_json("fit", wide, "--json", "--window-um", 20, "--beta", "free", "--weights", "uniform",
                    "--loss", "huber", "--starts", 2)
    assert got == want
    assert got != swelldem.fit(wide)  # the options were taken
    assert got["parameters"]["beta_k"]["fixed"] is False


def test_fix_as_dict_or_words(cli_json, compression):
    want = cli_json("fit", compression, "--json", "--fix", "beta_k=0.02")
    assert swelldem.fit(compression, fix={"beta_k": 0.02}) == want
    assert swelldem.fit(compression, fix="beta_k=0.02") == want


def test_fit_from_columns_in_memory(compression):
    with open(compression, newline="") as f:
        rows = list(csv.DictReader(f))
    columns = {name: [row[name] for row in rows] for name in rows[0]}
    for name in ("w_percent", "diameter_um", "displacement_um", "force_N"):
        columns[name] = np.array([float(v) for v in columns[name]])
    assert swelldem.fit(tests=columns) == swelldem.fit(compression)


def test_fit_from_columns_with_other_units(compression):
    """The columns' names carry their units, as a file's headers do."""
    with open(compression, newline="") as f:
        rows = list(csv.DictReader(f))
    um = swelldem.fit(tests={"test_id": [r["test_id"] for r in rows],
                             "w_percent": [float(r["w_percent"]) for r in rows],
                             "diameter_um": [float(r["diameter_um"]) for r in rows],
                             "displacement_um": [float(r["displacement_um"]) for r in rows],
                             "force_N": [float(r["force_N"]) for r in rows]})
    mm = swelldem.fit(tests={"test_id": [r["test_id"] for r in rows],
                             "w_percent": [float(r["w_percent"]) for r in rows],
                             "diameter_um": [float(r["diameter_um"]) for r in rows],
                             "displacement_mm": [float(r["displacement_um"]) / 1000 for r in rows],
                             "force_mN": [float(r["force_N"]) * 1000 for r in rows]})
    for name in um["parameter_order"]:
        assert mm["parameters"][name]["value"] == pytest.approx(um["parameters"][name]["value"], rel=1e-9)
    assert um["parameters"]["k0"]["value"] > 1e8  # the units were read: k0 in N/m^2


def test_lack_of_fit_raises_with_the_result(cli, compression):
    with pytest.raises(swelldem.NumericalError) as e:
        swelldem.fit(compression, fix="gamma_k=0", beta="fixed")
    p = cli("fit", compression, "--fix", "gamma_k=0", "--beta", "fixed", check=False)
    assert p.returncode == 3
    assert e.value.message in p.stderr
    assert e.value.result["lack_of_fit"]["rejected"] is True
    accepted = swelldem.fit(compression, fix="gamma_k=0", beta="fixed", accept_lack_of_fit=True)
    assert accepted["parameters"] == e.value.result["parameters"]


def test_contradicting_options_are_input_errors(compression):
    with pytest.raises(swelldem.InputError, match="contradict"):
        swelldem.fit(compression, beta="free", fix={"beta_k": 0.1})
    with pytest.raises(swelldem.InputError, match="--starts"):
        swelldem.fit(compression, starts=0)
    with pytest.raises(swelldem.InputError, match="--mode"):
        swelldem.fit(compression, mode="three-stage")
    with pytest.raises(TypeError):
        swelldem.fit(compression, no_such_option=1)
