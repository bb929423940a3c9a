"""footsteps.json: the DESIGN.md keys exactly, and a lossless round trip."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import pytest

from passo.errors import FileMissing, InvalidArgument
from passo.footsteps import FootstepPlan, FootstepPlanner

TOP_KEYS = {"status", "footsteps", "feet", "cost", "epsilon", "expansions", "planning_time_s", "solutions",
            "stopped_by", "budget"}


@pytest.fixture(scope="module")
def plan(map_factory, nao, nao_set, small_params):
    fm = map_factory(1.3, 0.9)
    params = replace(small_params, initial_epsilon=2.0, epsilon_decrease=0.5)
    return FootstepPlanner(fm, nao, params, footstep_set=nao_set).plan((0.25, 0.45, 0.0), (1.0, 0.5, 0.3))


def test_file_has_the_contract_keys(plan, tmp_path):
    p = tmp_path / "footsteps.json"
    plan.to_json(p)
    d = json.loads(p.read_text())
    assert set(d) == TOP_KEYS
    assert d["status"] == "exact"
    assert all(set(f) == {"side", "x", "y", "z", "yaw"} for f in d["footsteps"])
    assert set(d["feet"]) == {"left", "right"}
    assert all(set(v) == {"frame", "sole"} and len(v["sole"]) == 4 for v in d["feet"].values())
    assert all(set(s) == {"epsilon", "cost", "time_s", "expansions"} for s in d["solutions"])
    assert d["stopped_by"] in ("final_epsilon", "first_solution", "exhausted", "max_expansions", "time_limit")
    assert set(d["budget"]) == {"max_expansions", "time_limit_s"}
    assert [f["side"] for f in d["footsteps"][:2]] in (["left", "right"], ["right", "left"])


def test_round_trip(plan, tmp_path):
    p = tmp_path / "plan.json"
    plan.to_json(p)
    back = FootstepPlan.from_json(p)
    assert back.footsteps == plan.footsteps
    assert back.cost == pytest.approx(plan.cost) and back.status == plan.status
    assert [s.cost for s in back.solutions] == pytest.approx([s.cost for s in plan.solutions])


def test_no_plan_writes_null_cost(tmp_path, nao):
    empty = FootstepPlan("infeasible", [], {"left": {"frame": "l", "sole": []}, "right": {"frame": "r", "sole": []}},
                         math.inf, 8.0, 10, 0.1)
    p = tmp_path / "none.json"
    empty.to_json(p)
    assert json.loads(p.read_text())["cost"] is None
    assert math.isinf(FootstepPlan.from_json(p).cost)


def test_bad_files(tmp_path):
    with pytest.raises(FileMissing):
        FootstepPlan.from_json(tmp_path / "missing.json")
    p = tmp_path / "bad.json"
    p.write_text('{"status": "exact"}')
    with pytest.raises(InvalidArgument, match="not a footsteps.json"):
        FootstepPlan.from_json(p)
    with pytest.raises(InvalidArgument, match="status"):
        FootstepPlan("great", [], {}, 0.0, 1.0, 0, 0.0)
