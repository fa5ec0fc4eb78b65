"""swelldem.Scene: keys as attributes and items, validated as the command line validates."""
import pytest

import swelldem
from conftest import SMALL_SCENE


def test_keys_as_attributes_and_items(data):
    s = swelldem.Scene()
    assert s.path == str(data / "scenes" / "oedometer.toml")
    assert s.n_particles == 407 and s["n_particles"] == 407
    assert s.contact_law == "hertz_mindlin"
    s.n_particles = 30
    s["force"] = 0.25
    assert s.n_particles == 30 and s.force == 0.25
    assert s.overrides == ["n_particles=30", "force=0.25"]
    assert "k0" in s and "no_such_key" not in s
    assert set(s.keys()) == set(s.to_dict())


def test_to_toml_reads_back_to_the_same_scene(tmp_path):
    s = swelldem.Scene(set=SMALL_SCENE)
    path = tmp_path / "scene.toml"
    path.write_text(s.to_toml())
    assert swelldem.Scene(path).to_dict() == s.to_dict()


def test_refused_values_leave_the_scene_unchanged(cli):
    s = swelldem.Scene()
    with pytest.raises(swelldem.InputError) as e:
        s.force = -1
    assert s.force == 0.5 and s.overrides == []
    p = cli("simulate", "--set", "force=-1", "--out", "/nonexistent/never", check=False)
    assert p.returncode == 2 and e.value.message in p.stderr
    with pytest.raises(swelldem.InputError, match="unknown scene key"):
        s.no_such_key = 1
    with pytest.raises(AttributeError):
        s.no_such_key


def test_bad_scene_file_names_file_and_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("n_particles = 20\nforce = \"heavy\"\n")
    with pytest.raises(swelldem.InputError) as e:
        swelldem.Scene(path)
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(path)
    assert e.value.line == 2


def test_the_3d_cell_keys_through_scene_and_set(cli):
    s = swelldem.Scene(set={"dimension": 3, "n_particles": 150})
    assert s.dimension == 3 and swelldem.Scene().dimension == 2
    assert "dimension = 3" in s.to_toml()
    r = swelldem.simulate(s, set={"steps": 1000, "curve_points": 2})
    assert r["summary"]["scene"]["dimension"] == 3 and r["summary"]["scene"]["n_particles"] == 150
    assert "dimension = 3" in r["scene"]
    with pytest.raises(swelldem.InputError) as e:
        s.dimension = 4
    assert s.dimension == 3
    p = cli("simulate", "--set", "dimension=4", "--out", "/nonexistent/never", check=False)
    assert p.returncode == 2 and e.value.message in p.stderr
