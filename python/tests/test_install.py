"""The installed module (cmake --install into a fresh prefix) runs from there on its own data."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = """
import json, swelldem
r = swelldem.calibrate(members=2, threads=2, force=0.2, tau_h=5, set={"n_particles": 24, "width": 4e-3})
print(json.dumps({"module": swelldem.__file__, "data": swelldem.data_dir(),
                  "inputs": [r["summary"]["inputs"][k]["file"] for k in ("compression", "measured", "scene")]}))
"""


def test_installed_module_uses_the_installed_data(tmp_path):
    build = os.environ.get("SWELLDEM_BUILD_DIR")
    if not build:
        pytest.fail("SWELLDEM_BUILD_DIR must name the build folder (ctest sets it)")
    prefix = tmp_path / "prefix"
    subprocess.run([os.environ.get("SWELLDEM_CMAKE", "cmake"), "--install", build, "--prefix", prefix], check=True,
                   capture_output=True)
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "swelldem" / "__init__.py").is_file()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"} | {"PYTHONPATH": str(site)}
    p = subprocess.run([sys.executable, "-c", SCRIPT], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    got = json.loads(p.stdout)
    share = str(prefix / "share" / "swelldem" / "data")
    assert got["module"].startswith(str(site))
    assert got["data"] == share
    for file in got["inputs"]:
        assert file.startswith(share), file
