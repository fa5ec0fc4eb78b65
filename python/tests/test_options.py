"""Every option of the commands, in the module: the same names as `--help` lists, the same numbers."""
import inspect
import json
import re

import pytest

import swelldem

# What only one side has: the command prints (--json, --quiet, --help); the module returns and
# calls back (progress) and fit takes its file as `path` or its columns as `tests`.
CLI_ONLY = {"help", "json", "quiet"}
MODULE_ONLY = {"progress", "path", "tests"}


def cli_options(cli, command):
    """The long options `swelldem COMMAND --help` lists, with `_` for `-`."""
    names = re.findall(r"^\s+(?:-\w,)?--([A-Za-z0-9][A-Za-z0-9-]*)", cli(command, "--help").stdout, re.M)
    assert names, f"no option found in `swelldem {command} --help`"
    return {n.replace("-", "_") for n in names}


@pytest.mark.parametrize("command", ["fit", "calibrate", "infer"])
def test_module_takes_every_option_the_command_lists(cli, command):
    module = set(inspect.signature(getattr(swelldem, command)).parameters)
    assert module - MODULE_ONLY == cli_options(cli, command) - CLI_ONLY


@pytest.fixture(scope="module")
def machine_raw(data):
    """The lab samples as a machine writes them: 50 raw records (air before contact, tare, noise)."""
    return data / "compression" / "machine_raw" / "manifest.csv"


RECORD_CASES = [
    {"contact": "onset"},
    {"contact": "toe", "contact_sd": 8, "baseline_readings": 3},
    {"at_break": "end", "cyclic": "mean", "cycle_tolerance": 0.1},
]


def _cli_words(options):
    words = []
    for k, v in options.items():
        words += [f"--{k.replace('_', '-')}"] + ([] if v is True else [v])
    return words


@pytest.mark.parametrize("options", RECORD_CASES, ids=lambda o: ",".join(o))
def test_record_options_equal_cli(cli, cli_json, machine_raw, options):
    got = swelldem.fit(machine_raw, **options)
    assert got == cli_json("fit", machine_raw, "--json", *_cli_words(options))


def test_record_options_are_taken(machine_raw):
    toe = swelldem.fit(machine_raw)
    onset = swelldem.fit(machine_raw, contact="onset")
    assert onset["parameters"]["k0"]["value"] != toe["parameters"]["k0"]["value"]


def test_record_refusal_equals_cli(cli, machine_raw):
    """contact off reads the forces as written: the raw records' negative forces are refused."""
    with pytest.raises(swelldem.InputError) as e:
        swelldem.fit(machine_raw, contact="off")
    p = cli("fit", machine_raw, "--contact", "off", "--json", check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"swelldem: input error: {e.value}"
    assert e.value.file.endswith(".csv") and e.value.line > 0


@pytest.mark.parametrize("options, option", [({"contact": "air"}, "--contact"), ({"contact_sd": 0}, "--contact-sd"),
                                             ({"baseline_readings": 1}, "--baseline-readings"),
                                             ({"at_break": "stop"}, "--at-break"), ({"cyclic": "last"}, "--cyclic"),
                                             ({"cycle_tolerance": 1.5}, "--cycle-tolerance")])
def test_record_options_refused_by_name(machine_raw, options, option):
    with pytest.raises(swelldem.InputError, match=f"^{option}: "):
        swelldem.fit(machine_raw, **options)


def test_fit_out_writes_the_cli_folder(cli, machine_raw, tmp_path):
    cli("fit", machine_raw, "--contact", "onset", "--out", tmp_path / "cli", "--no-plot")
    swelldem.fit(machine_raw, contact="onset", out=tmp_path / "py", no_plot=True)
    names = sorted(f.name for f in (tmp_path / "cli").iterdir())
    assert names == sorted(f.name for f in (tmp_path / "py").iterdir())
    assert "fit.json" in names and "residuals.csv" in names
    assert (tmp_path / "py" / "residuals.csv").read_bytes() == (tmp_path / "cli" / "residuals.csv").read_bytes()
    # fit.json: the same but for the solver's own clock.
    got, want = (json.loads((tmp_path / side / "fit.json").read_text()) for side in ("py", "cli"))
    for j in (got, want):
        j["solver"].pop("seconds")
    assert got == want


def test_fit_out_refuses_the_input_folder(machine_raw):
    with pytest.raises(swelldem.InputError):
        swelldem.fit(machine_raw, out=machine_raw.parent)
