"""All colliding pairs among moving polytopes, every frame, equal to the brute-force answer."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest

from passo.collision import METHODS, MovingObjectsScene, brute_force_pairs
from passo.errors import InvalidArgument


def polytopes(n, radius, rng):
    out = []
    for _ in range(n):
        v = rng.normal(size=(30, 3))
        v *= radius / np.linalg.norm(v, axis=1, keepdims=True)
        pts = coal.StdVec_Vec3s()
        for p in v:
            pts.append(p)
        out.append(coal.Convex.convexHull(pts, True, ""))
    return out


def moving(n, frames, rng, L=1.0, speed=0.004):
    p = rng.uniform(0, L, (n, 3))
    v = rng.normal(size=(n, 3)) * speed
    R = np.array([pin.exp3(rng.normal(size=3)) for _ in range(n)])
    W = np.array([pin.exp3(rng.normal(size=3) * 0.03) for _ in range(n)])
    for _ in range(frames):
        p = p + v
        out = (p < 0) | (p > L)
        v[out] *= -1
        p = np.clip(p, 0, L)
        R = R @ W
        yield R, p


@pytest.mark.parametrize("method", METHODS)
def test_pairs_equal_brute_force_every_frame(method):
    rng = np.random.default_rng(4)
    shapes = polytopes(150, 0.06, rng)
    scene = MovingObjectsScene(shapes, method=method)
    seen = 0
    for R, p in moving(150, 12, rng):
        scene.update(R, p)
        want = brute_force_pairs(shapes, R, p)
        assert np.array_equal(scene.colliding_pairs(), want)
        seen += len(want)
    assert seen > 30  # the scene does have collisions


def test_culled_brute_force_equals_full_brute_force():
    rng = np.random.default_rng(1)
    shapes = polytopes(60, 0.1, rng)
    R, p = next(moving(60, 1, rng))
    a = brute_force_pairs(shapes, R, p, cull=True)
    b = brute_force_pairs(shapes, R, p, cull=False)
    assert len(a) > 3 and np.array_equal(a, b)


def test_other_shapes_are_decided_by_coal():
    shapes = [coal.Sphere(0.1), coal.Box(0.2, 0.2, 0.2), coal.Sphere(0.1)]
    scene = MovingObjectsScene(shapes)
    R = np.tile(np.eye(3), (3, 1, 1))
    scene.update(R, np.array([[0, 0, 0], [0.15, 0, 0], [1, 0, 0]], float))
    assert scene.colliding_pairs().tolist() == [[0, 1]]


def test_bad_inputs():
    with pytest.raises(InvalidArgument, match="method"):
        MovingObjectsScene([coal.Sphere(0.1)], method="octree")
    scene = MovingObjectsScene([coal.Sphere(0.1)] * 2)
    with pytest.raises(InvalidArgument, match="poses"):
        scene.update(np.eye(3), np.zeros(3))
    with pytest.raises(InvalidArgument, match="NaN"):
        scene.update(np.tile(np.eye(3), (2, 1, 1)), np.full((2, 3), np.nan))
