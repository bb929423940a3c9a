"""Batched box–box and box–sphere tests agree with coal's exact answer."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from passo.collision.batch_primitives import box_spheres_overlap, obb_overlap


def _rand_rot(rng, n):
    return np.array([pin.exp3(rng.normal(size=3) * 2) for _ in range(n)])


def test_obb_overlap_matches_coal():
    rng = np.random.default_rng(0)
    n = 600
    Ra, Rb = _rand_rot(rng, n), _rand_rot(rng, n)
    ca = np.zeros((n, 3))
    cb = rng.uniform(-0.12, 0.12, (n, 3))
    ha, hb = np.array([0.05, 0.03, 0.1]), np.array([0.02, 0.08, 0.04])
    got = obb_overlap(Ra.transpose(1, 2, 0), ca.T, ha, Rb.transpose(1, 2, 0), cb.T, hb)
    A, B = coal.Box(*(2 * ha)), coal.Box(*(2 * hb))
    want = []
    for k in range(n):
        res = coal.CollisionResult()
        want.append(coal.collide(A, coal.Transform3s(Ra[k], ca[k]), B, coal.Transform3s(Rb[k], cb[k]),
                                 coal.CollisionRequest(), res) > 0)
    want = np.array(want)
    assert 0.2 < want.mean() < 0.8
    assert np.array_equal(got, want)


def test_box_sphere_matches_coal():
    rng = np.random.default_rng(1)
    n = 600
    R = _rand_rot(rng, n)
    c = rng.uniform(-0.1, 0.1, (n, 3))
    h = np.array([0.05, 0.03, 0.1])
    s = rng.uniform(-0.2, 0.2, (n, 3))
    rad = np.array([0.04])
    got = box_spheres_overlap(R.transpose(1, 2, 0), c.T, h, s.T[:, None, :], rad)
    A, S = coal.Box(*(2 * h)), coal.Sphere(rad[0])
    want = []
    for k in range(n):
        res = coal.CollisionResult()
        want.append(coal.collide(A, coal.Transform3s(R[k], c[k]), S, coal.Transform3s(np.eye(3), s[k]),
                                 coal.CollisionRequest(), res) > 0)
    want = np.array(want)
    assert 0.1 < want.mean() < 0.9
    assert np.array_equal(got, want)


def test_compiled_box_tests_equal_numpy():
    """The kernel's scalar and block-wide separating-axis tests answer as obb_overlap."""
    from passo.collision import _sphere_kernels as K

    rng = np.random.default_rng(4)
    n = 2000
    Ra, Rb = _rand_rot(rng, n), _rand_rot(rng, n)
    cb = rng.uniform(-0.12, 0.12, (n, 3))
    ha, hb = np.array([0.05, 0.03, 0.1]), np.array([0.02, 0.08, 0.04])
    want = obb_overlap(Ra.transpose(1, 2, 0), np.zeros((3, n)), ha, Rb.transpose(1, 2, 0), cb.T, hb)
    assert 0.2 < want.mean() < 0.8
    R = np.zeros((3, 3, 3))
    p = np.zeros((3, 3))
    eye, zero = np.eye(3), np.zeros(3)
    scalar = []
    for k in range(n):
        R[1], R[2], p[2] = Ra[k], Rb[k], cb[k]
        scalar.append(K.boxes_overlap(R, p, 1, eye, zero, ha, True, 2, eye, zero, hb, True))
    assert np.array_equal(scalar, want)
    RB = np.zeros((3, 12, n))
    RB[1, :9], RB[2, :9] = Ra.reshape(n, 9).T, Rb.reshape(n, 9).T
    RB[2, 9:] = cb.T
    out = np.zeros(n, dtype=bool)
    K.sat_lanes_py(RB, 1, zero, ha, 2, zero, hb, out)
    assert np.array_equal(out, want)
    # a box rotated in its joint's frame: the scalar test composes the two rotations
    G = pin.exp3(np.array([0.3, -0.2, 0.5]))
    rot = []
    for k in range(200):
        R[1], R[2], p[2] = Ra[k] @ G.T, Rb[k], cb[k]
        rot.append(K.boxes_overlap(R, p, 1, G, zero, ha, False, 2, eye, zero, hb, True))
    assert np.array_equal(rot, want[:200])


def test_sincos_matches_libm():
    from passo.collision import _sphere_kernels as K

    x = np.concatenate([np.linspace(-20, 20, 20001), [0.0, np.pi / 4, -np.pi / 2, np.pi, 3 * np.pi / 4]])
    s, c = K.sincos_py(x)
    assert np.abs(s - np.sin(x)).max() < 1e-13
    assert np.abs(c - np.cos(x)).max() < 1e-13
