"""Scenario files: the minimum works, every mistake is named with how to fix it."""

from __future__ import annotations

from pathlib import Path

import pytest

from passo.errors import FileMissing, ScenarioError
from passo.scenario import EXAMPLE, load_scenario, scenario_from_dict

MINIMUM = {"start": [0.0, 0.0, 0.0], "goal": [2.0, 1.0, 1.57], "world": {"source": "room"},
           "robot": {"source": "robovie-x"}}


def test_the_minimum_scenario(tmp_path: Path) -> None:
    f = tmp_path / "s.toml"
    f.write_text(EXAMPLE.replace("willowgarage.dae", "room"))
    s = load_scenario(f)
    assert s.start == (0.0, 0.0, 0.0) and s.goal == (2.0, 1.0, 1.57)
    assert s.world["source"] == "room" and s.robot["source"] == "robovie-x"
    assert s.walking.generator == "lipm" and s.simulation is None
    assert Path(s.output.dir) == tmp_path / "passo-walk"


def test_optional_tables(tmp_path: Path) -> None:
    (tmp_path / "m.obj").write_text("v 0 0 0\n")
    f = tmp_path / "s.toml"
    f.write_text('start = [0, 0, 0]\ngoal = [1, 0, 0]\nseed = 3\n[world]\nsource = "m.obj"\nresolution = 0.02\n'
                 '[robot]\nsource = "passo-mini"\n[footsteps]\ntime_limit = 1.5\n[walking]\ngenerator = "preview"\n'
                 'single_support = 0.6\n[simulation]\nkp = 5.0\n[output]\ndir = "out"\nreport = false\n')
    s = load_scenario(f)
    assert s.world["source"] == str((tmp_path / "m.obj").resolve())  # relative to the scenario file
    assert s.footsteps == {"time_limit": 1.5}
    assert s.walking.generator == "preview" and s.walking.single_support == 0.6
    assert s.simulation == {"kp": 5.0} and s.seed == 3
    assert s.output.dir == str(tmp_path / "out") and s.output.report is False
    s2 = scenario_from_dict({**MINIMUM, "simulation": {"enabled": False}})
    assert s2.simulation is None


@pytest.mark.parametrize("key", ["start", "goal", "world", "robot"])
def test_missing_key_names_it_and_shows_an_example(key: str) -> None:
    doc = {k: v for k, v in MINIMUM.items() if k != key}
    with pytest.raises(ScenarioError, match=f"missing the key '{key}'") as e:
        scenario_from_dict(doc)
    assert "start = [0.0, 0.0, 0.0]" in str(e.value) and "[robot]" in str(e.value)


def test_missing_source_names_the_table() -> None:
    with pytest.raises(ScenarioError, match=r"\[world\] is missing the key 'source'"):
        scenario_from_dict({**MINIMUM, "world": {"resolution": 0.05}})


@pytest.mark.parametrize(("doc", "key", "hint"), [
    ({**MINIMUM, "walkng": {}}, "walkng", "walking"),
    ({**MINIMUM, "walking": {"single_suport": 0.5}}, "single_suport", "single_support"),
    ({**MINIMUM, "world": {"source": "room", "resolutoin": 0.05}}, "resolutoin", "resolution"),
    ({**MINIMUM, "footsteps": {"time_limt": 1.0}}, "time_limt", "time_limit"),
    ({**MINIMUM, "output": {"directory": "x"}}, "directory", "dir"),
])
def test_unknown_key_names_it_and_the_keys_it_could_be(doc: dict, key: str, hint: str) -> None:
    with pytest.raises(ScenarioError, match=f"unknown key '{key}'; did you mean '{hint}'") as e:
        scenario_from_dict(doc)
    assert "the keys it can have:" in str(e.value)


def test_bad_values() -> None:
    with pytest.raises(ScenarioError, match=r"start must be \[x, y, yaw\]"):
        scenario_from_dict({**MINIMUM, "start": [0, 0]})
    with pytest.raises(ScenarioError, match="unknown walking generator 'zmp'; known: lipm, preview"):
        scenario_from_dict({**MINIMUM, "walking": {"generator": "zmp"}})
    with pytest.raises(ScenarioError, match="seed must be an integer"):
        scenario_from_dict({**MINIMUM, "seed": "x"})


def test_files(tmp_path: Path) -> None:
    with pytest.raises(FileMissing, match="scenario file not found"):
        load_scenario(tmp_path / "nope.toml")
    f = tmp_path / "bad.toml"
    f.write_text("start = [0, 0\n")
    with pytest.raises(ScenarioError, match="not a valid TOML file"):
        load_scenario(f)


def test_footstep_clearance_auto_or_metres() -> None:
    base = {"start": [0, 0, 0], "goal": [1, 0, 0], "world": {"source": "empty"}, "robot": {"source": "passo-mini"}}
    assert scenario_from_dict({**base, "footsteps": {"clearance": "auto"}}).footsteps["clearance"] == "auto"
    assert scenario_from_dict({**base, "footsteps": {"clearance": 0.05}}).footsteps["clearance"] == 0.05
    with pytest.raises(ScenarioError, match="clearance"):
        scenario_from_dict({**base, "footsteps": {"clearance": -0.1}})
    with pytest.raises(ScenarioError, match="clearance"):
        scenario_from_dict({**base, "footsteps": {"clearance": "wide"}})


def test_auto_clearance_covers_the_standing_body() -> None:
    """The body reaches this far beyond the soles: a wall at the sole's clearance does not touch it."""
    from passo.pipeline import body_clearance
    from passo.robot import load_robot

    for name in ("robovie-x", "passo-mini"):
        c = body_clearance(load_robot(name), margin=0.0)
        assert 0.0 < c < 0.1
        assert body_clearance(load_robot(name)) == pytest.approx(c + 0.02, abs=1e-4)
