"""The library's failures as Python exceptions, with the command line's messages."""
import pytest

import swelldem


def test_input_error_has_file_line_column_and_the_cli_message(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("test_id,w_percent,diameter_um,displacement_um,force_N\na,4,600,1,0.1\na,4,600,2,zz\n")
    with pytest.raises(swelldem.InputError) as e:
        swelldem.fit(bad)
    err = e.value
    assert isinstance(err, ValueError)
    assert (err.file, err.line, err.column, err.column_name) == (str(bad), 3, 5, "force_N")
    assert str(err) == err.message
    p = cli("fit", bad, check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"swelldem: input error: {err.message}"


def test_input_error_without_a_place(compression):
    with pytest.raises(swelldem.InputError) as e:
        swelldem.fit(compression, window_um=-1)
    assert e.value.file is None and e.value.line is None and e.value.column is None


def test_numerical_error_is_a_runtime_error(compression):
    with pytest.raises(RuntimeError) as e:
        swelldem.fit(compression, fix="gamma_k=0", beta="fixed")
    assert isinstance(e.value, swelldem.NumericalError)
    assert "lack-of-fit" in e.value.message


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(swelldem.InputError):
        swelldem.fit(tmp_path / "none.csv")
