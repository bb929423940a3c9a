"""Paden–Kahan subproblems, batched: each one undoes a rotation it is given."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from passo.kinematics.paden_kahan import rotate, sp1, sp2, sp3_const

AXES = st.sampled_from(["x", "-y", "z", "random"])


def _axis(kind: str, rng: np.random.Generator) -> np.ndarray:
    if kind == "random":
        w = rng.normal(size=3)
        return w / np.linalg.norm(w)
    w = np.zeros(3)
    w["xyz".index(kind[-1])] = -1.0 if kind.startswith("-") else 1.0
    return w


def _rodrigues(w: np.ndarray, th: float) -> np.ndarray:
    K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), kind=AXES)
def test_rotate_and_sp1(seed, kind):
    rng = np.random.default_rng(seed)
    w = _axis(kind, rng)
    th = rng.uniform(-np.pi, np.pi, 64)
    u = rng.normal(size=(3, 64))
    v = rotate(w, np.cos(th), np.sin(th), u)
    expected = np.stack([_rodrigues(w, t) @ u[:, k] for k, t in enumerate(th)], axis=1)
    np.testing.assert_allclose(v, expected, atol=1e-12)
    ang, c, s = sp1(w, u, v)
    np.testing.assert_allclose(np.angle(np.exp(1j * (ang - th))), 0.0, atol=1e-9)
    np.testing.assert_allclose(c, np.cos(ang), atol=1e-12)
    np.testing.assert_allclose(s, np.sin(ang), atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), ka=AXES, kb=AXES)
def test_sp2_finds_a_pair_that_reproduces_the_vector(seed, ka, kb):
    rng = np.random.default_rng(seed)
    wa, wb = _axis(ka, rng), _axis(kb, rng)
    if np.linalg.norm(np.cross(wa, wb)) < 0.1:
        wb = _axis("random", rng)
    ta, tb = rng.uniform(-np.pi, np.pi, (2, 64))
    u = rng.normal(size=(3, 64))
    w = rotate(wa, np.cos(ta), np.sin(ta), rotate(wb, np.cos(tb), np.sin(tb), u))
    (a, ca, sa), (b, cb, sb), g2 = sp2(wa, wb, u, w)
    assert np.all(g2 > -1e-9)
    for k in range(2):
        back = rotate(wa, ca[k], sa[k], rotate(wb, cb[k], sb[k], u))
        np.testing.assert_allclose(back, w, atol=1e-9)
        np.testing.assert_allclose([ca[k], sa[k]], [np.cos(a[k]), np.sin(a[k])], atol=1e-12)
    # the original pair is one of the two roots
    hit = [
        np.abs(np.angle(np.exp(1j * (a[k] - ta)))) + np.abs(np.angle(np.exp(1j * (b[k] - tb))))
        for k in range(2)
    ]
    assert np.all(np.minimum(*hit) < 1e-6)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), kind=AXES)
def test_sp3_puts_the_point_at_the_distance(seed, kind):
    rng = np.random.default_rng(seed)
    w, r = _axis(kind, rng), rng.normal(size=3)
    p, q = rng.normal(size=3), rng.normal(size=3)
    th = rng.uniform(-np.pi, np.pi, 32)
    moved = r[:, None] + rotate(w, np.cos(th), np.sin(th), p - r)
    delta = np.linalg.norm(moved - q[:, None], axis=0)
    plus, minus, cphi = sp3_const(w, r, p, q, delta)
    assert np.all(np.abs(cphi) <= 1 + 1e-9)
    for t, c, s in (plus, minus):
        np.testing.assert_allclose([c, s], [np.cos(t), np.sin(t)], atol=1e-9)
        again = r[:, None] + rotate(w, c, s, p - r)
        np.testing.assert_allclose(np.linalg.norm(again - q[:, None], axis=0), delta, atol=1e-7)
    # farther than the point can ever get: reported through |cos φ| > 1
    _, _, c_far = sp3_const(w, r, p, q, np.array([1e3]))
    assert np.abs(c_far[0]) > 1
