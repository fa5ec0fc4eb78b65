"""Shared by the module's tests: the command line to compare with, the shipped data, a small scene.

ctest runs these with PYTHONPATH=build/python and SWELLDEM_CLI the program built beside the module.
"""
import json
import os
import subprocess
from pathlib import Path

import pytest

import swelldem

# Twenty particles, a short rate-driven swelling: a run of well under a second.
SMALL_SCENE = {"n_particles": 20, "steps": 20000, "curve_points": 10}


def _cli_path():
    path = os.environ.get("SWELLDEM_CLI")
    if not path or not Path(path).is_file():
        pytest.fail("SWELLDEM_CLI must name the built swelldem program (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs `swelldem ARGS...`; returns the completed process (stdout as text)."""
    program = _cli_path()

    def run(*args, check=True):
        p = subprocess.run([program, *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"swelldem {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args: json.loads(cli(*args).stdout)


@pytest.fixture(scope="session")
def data():
    return Path(swelldem.data_dir())


@pytest.fixture(scope="session")
def compression(data):
    return data / "compression" / "synthetic_couscous.csv"


def set_args(scene):
    """--set key=value for each key of a dict."""
    args = []
    for k, v in scene.items():
        args += ["--set", f"{k}={v}"]
    return args
