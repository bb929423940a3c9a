"""The thesis' LIP-3D equations reproduced numerically (eq. 9.10–9.28)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from passo.walking.lip import (
    best_support_point,
    foot_placement,
    lip_state,
    modified_foot_placement,
    primitive,
    primitive_end_velocity,
    time_constant,
)

Z_C = 0.2
T_C = time_constant(Z_C)


def integrate(x0: float, v0: float, zmp, t_end: float) -> tuple[float, float]:
    """Numerical integration of eq. 9.10, ẍ = (x − p(t)) / T_c², for a ZMP function p(t)."""
    sol = solve_ivp(lambda t, y: [y[1], (y[0] - zmp(t)) / T_C**2], (0.0, t_end), [x0, v0],
                    rtol=1e-11, atol=1e-13)
    return float(sol.y[0, -1]), float(sol.y[1, -1])


@settings(max_examples=25, deadline=None)
@given(x0=st.floats(-0.1, 0.1), v0=st.floats(-0.5, 0.5), p=st.floats(-0.1, 0.1), t=st.floats(0.05, 0.8))
def test_closed_form_matches_integration_constant_zmp(x0: float, v0: float, p: float, t: float) -> None:
    x, v, a, zmp = lip_state(np.array([t]), x0, v0, p, T_C)
    xn, vn = integrate(x0, v0, lambda _t: p, t)
    assert x[0] == pytest.approx(xn, abs=1e-8)
    assert v[0] == pytest.approx(vn, abs=1e-7)
    assert a[0] == pytest.approx((x[0] - p) / T_C**2)  # eq. 9.10 itself
    assert zmp[0] == p


def test_closed_form_matches_integration_linear_zmp() -> None:
    x0, v0, p0, p1, T = 0.01, 0.2, 0.0, 0.05, 0.1
    x, v, _, p = lip_state(np.array([T]), x0, v0, p0, T_C, p1=p1, duration=T)
    xn, vn = integrate(x0, v0, lambda t: p0 + (p1 - p0) * t / T, T)
    assert (x[0], v[0]) == pytest.approx((xn, vn), abs=1e-8)
    assert p[0] == pytest.approx(p1)


@pytest.mark.parametrize("t_sup", [0.4, 0.8])
def test_primitive_9_17_9_18_is_a_step_of_the_lip(t_sup: float) -> None:
    """From the primitive's start state, integrating 9.10 over one step gives its end state."""
    sx, sy = 0.06, 0.1
    vx, vy = primitive_end_velocity(sx / 2, sy / 2, t_sup, T_C)
    # sagittal: starts at −x̄ behind the support with v̄, ends at +x̄ with v̄
    assert integrate(-sx / 2, float(vx), lambda _t: 0.0, t_sup) == pytest.approx((sx / 2, float(vx)), abs=1e-8)
    # lateral: starts at ȳ (toward the other foot) moving toward the support, comes back to ȳ
    assert integrate(sy / 2, -float(vy), lambda _t: 0.0, t_sup) == pytest.approx((sy / 2, float(vy)), abs=1e-8)


def test_primitive_without_double_support_is_the_closed_form() -> None:
    x_bar, v_bar = primitive(np.array([0.06, 0.1]), 0.5, 0.0, T_C)
    vx, vy = primitive_end_velocity(0.03, 0.05, 0.5, T_C)
    assert x_bar == pytest.approx([0.03, 0.05])
    assert v_bar == pytest.approx([float(vx), float(vy)])


def test_primitive_with_double_support_is_periodic() -> None:
    """A cycle (double support to the next point, single support on it) maps the primitive's
    end state to itself, shifted by the stride (sagittal) or mirrored (lateral)."""
    sx, sy, ts, td = 0.06, 0.1, 0.5, 0.1
    (x, y), (vx, vy) = primitive(np.array([sx, sy]), ts, td, T_C)

    def cycle(x0: float, v0: float, s: float) -> tuple[float, float]:
        x1, v1 = integrate(x0, v0, lambda t: s * t / td, td)
        return integrate(x1, v1, lambda _t: s, ts)

    assert cycle(x, vx, sx) == pytest.approx((x + sx, vx), abs=1e-8)
    assert cycle(y, vy, sy) == pytest.approx((sy - y, -vy), abs=1e-8)


def test_foot_placement_9_19_to_9_21_alternates_and_turns() -> None:
    p1 = foot_placement(np.zeros(2), 0.0, np.array([0.1, 0.2]), 1)
    assert p1 == pytest.approx([0.1, 0.2])  # n odd: −(−1)^n = +1
    p2 = foot_placement(p1, 0.0, np.array([0.1, 0.2]), 2)
    assert p2 == pytest.approx([0.2, 0.0])
    p3 = foot_placement(np.zeros(2), np.pi / 2, np.array([0.1, 0.0]), 1)
    assert p3 == pytest.approx([0.0, 0.1])


def _cost(p: float, xi: float, vi: float, xd: float, vd: float, ts: float, td: float, p_prev: float,
          a: float, b: float) -> float:
    if td > 0:
        xi, vi = integrate(xi, vi, lambda t: p_prev + (p - p_prev) * t / td, td)
    xf, vf = integrate(xi, vi, lambda _t: p, ts)
    return a * (xd - xf) ** 2 + b * (vd - vf) ** 2


@pytest.mark.parametrize(("a", "b"), [(10.0, 1.0), (1.0, 5.0)])
def test_modified_foot_placement_9_28_minimizes_the_cost(a: float, b: float) -> None:
    xi, vi, xd, vd, ts = -0.02, 0.25, 0.04, 0.3, 0.5
    p = float(modified_foot_placement(xi, vi, xd, vd, ts, T_C, a, b))
    best = minimize_scalar(lambda z: _cost(z, xi, vi, xd, vd, ts, 0.0, 0.0, a, b), bounds=(-0.2, 0.2),
                           method="bounded", options={"xatol": 1e-9})
    assert p == pytest.approx(best.x, abs=1e-6)
    assert float(best_support_point(xi, vi, 0.0, xd, vd, ts, 0.0, T_C, a, b)) == pytest.approx(p, abs=1e-10)


def test_best_support_point_with_double_support_minimizes_the_cost() -> None:
    xi, vi, xd, vd, ts, td, pp = -0.01, 0.2, 0.05, 0.25, 0.5, 0.1, -0.03
    p = float(best_support_point(xi, vi, pp, xd, vd, ts, td, T_C, 10.0, 1.0))
    best = minimize_scalar(lambda z: _cost(z, xi, vi, xd, vd, ts, td, pp, 10.0, 1.0), bounds=(-0.2, 0.2),
                           method="bounded", options={"xatol": 1e-9})
    assert p == pytest.approx(best.x, abs=1e-6)


def test_footsteps_from_walking_parameters_follow_9_19_to_9_21() -> None:
    from passo.walking import WalkingParams, footsteps_from_parameters, generate

    table = [(0.0, 0.2, 0.0), (0.3, 0.2, 0.0), (0.3, 0.2, 0.0), (0.3, 0.2, 0.2), (0.3, 0.2, 0.2)]
    fs = footsteps_from_parameters(table)
    assert [f["side"] for f in fs] == ["right", "left", "right", "left", "right", "left", "right"]
    xy = np.array([[f["x"], f["y"]] for f in fs])
    assert xy[2] == pytest.approx([0.3, -0.1]) and xy[3] == pytest.approx([0.6, 0.1])
    # each step is the stride rotated by the accumulated turn, from the previous foot
    theta = 0.2
    expect = xy[3] + np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]]) @ [0.3, -0.2]
    assert xy[4] == pytest.approx(expect)
    assert np.hypot(*(xy[-1] - xy[-2])) == pytest.approx(0.2)  # the closing step lands beside
    # Kajita's human-sized example walks: an HRP-sized stand-in spec (sole 0.2 × 0.1 m)
    sole = np.array([[0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05]])
    spec = SimpleNamespace(legs={s: SimpleNamespace(sole=sole) for s in ("left", "right")}, leg_length=0.8)
    plan = generate(fs, spec, WalkingParams(single_support=0.8), com_height=0.8)
    assert plan.zmp_margins().min() >= 0.01 - 1e-6
