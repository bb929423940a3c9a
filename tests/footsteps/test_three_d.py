"""3D mode: soles rest flat on the height map, steps up and down stay within the limits."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from passo.footsteps import FootstepPlanner, footstep_set_from_limits
from passo.world.floor_map import FloorMap

START, GOAL = (0.25, 0.45, 0.0), (1.05, 0.45, 0.0)


def platform_map(height: float) -> FloorMap:
    h = np.zeros((45, 65))
    h[:, 30:] = height  # a platform from x = 0.60 m on
    return FloorMap.from_occupancy(np.zeros(h.shape, bool), 0.02, (0.0, 0.0), height=h)


def cells_under(fm, f, spec):
    """Heights of every cell the sole rectangle overlaps (sampled densely)."""
    a, b = 0.5 * spec.sole_length, 0.5 * spec.sole_width
    u, v = np.meshgrid(np.linspace(-a, a, 40), np.linspace(-b, b, 25))
    c, s = math.cos(f.yaw), math.sin(f.yaw)
    x = f.x + c * u - s * v
    y = f.y + s * u + c * v
    return fm.height_at(np.stack([x.ravel(), y.ravel()], -1))


@pytest.fixture(scope="module")
def climber(nao):
    # A sole may not straddle the edge, so climbing needs steps longer than the sole (0.16 m).
    return replace(nao, max_forward=0.2, max_step_up=0.04, max_step_down=0.04)


@pytest.fixture(scope="module")
def climber_set(climber):
    return footstep_set_from_limits(climber)


def test_climbs_a_step_within_limits(climber, climber_set, small_params):
    fm = platform_map(0.03)
    params = replace(small_params, three_d=True, until_first_solution=True, initial_epsilon=2.0)
    plan = FootstepPlanner(fm, climber, params, footstep_set=climber_set).plan(START, GOAL)
    assert plan.status == "exact"
    assert plan.footsteps[0].z == pytest.approx(0.0) and plan.footsteps[-1].z == pytest.approx(0.03)
    for f in plan.footsteps:
        under = cells_under(fm, f, climber)
        assert np.ptp(under) <= params.flat_tolerance + 1e-12, f  # flat: not across the edge
        assert f.z == pytest.approx(under.max())
    for a, b in zip(plan.footsteps[1:], plan.footsteps[2:]):
        assert -climber.max_step_down - 1e-9 <= b.z - a.z <= climber.max_step_up + 1e-9


def test_too_high_step_is_infeasible(climber, climber_set, small_params):
    fm = platform_map(0.06)
    params = replace(small_params, three_d=True, num_angle_bins=8)
    plan = FootstepPlanner(fm, climber, params, footstep_set=climber_set).plan(START, GOAL)
    assert plan.status == "infeasible"


def test_two_d_mode_ignores_heights(climber, climber_set, small_params):
    fm = platform_map(0.06)
    params = replace(small_params, until_first_solution=True, initial_epsilon=2.0)
    plan = FootstepPlanner(fm, climber, params, footstep_set=climber_set).plan(START, GOAL)
    assert plan.status == "exact" and plan.footsteps[-1].z == pytest.approx(0.06)


def test_resumed_search_keeps_heights(climber, climber_set, small_params):
    fm = platform_map(0.03)
    params = replace(small_params, three_d=True, forward_search=False, until_first_solution=True,
                     initial_epsilon=2.0)
    planner = FootstepPlanner(fm, climber, params, footstep_set=climber_set)
    planner.plan(START, GOAL)
    plan = planner.replan(start_pose=(0.3, 0.42, 0.0))
    assert planner.last_resumed and plan.status == "exact"
    for a, b in zip(plan.footsteps[1:], plan.footsteps[2:]):
        assert -climber.max_step_down - 1e-9 <= b.z - a.z <= climber.max_step_up + 1e-9
    assert plan.footsteps[-1].z == pytest.approx(0.03)
