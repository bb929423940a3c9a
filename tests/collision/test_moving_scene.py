"""All colliding pairs among moving objects, every frame, equal to the brute-force coal answer."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest

from passo.collision import METHODS, MovingObjectsScene, brute_force_pairs
from passo.collision._gjk import AMBIGUOUS, APART, COLLIDE, gjk_pair
from passo.collision.moving_scene import TOL_ABS
from passo.errors import InvalidArgument


def hull(points):
    pts = coal.StdVec_Vec3s()
    for p in points:
        pts.append(np.asarray(p, dtype=float))
    return coal.Convex.convexHull(pts, True, "Qt")


def cube(h):
    return hull([(x, y, z) for x in (-h, h) for y in (-h, h) for z in (-h, h)])


def polytopes(n, radius, rng, points=30):
    """Convex hulls of random points on spheres; ``radius`` a number or an (n,) array."""
    radius = np.broadcast_to(np.asarray(radius, dtype=float), (n,))
    out = []
    for r in radius:
        v = rng.normal(size=(points, 3))
        out.append(hull(v * (r / np.linalg.norm(v, axis=1, keepdims=True))))
    return out


def moving(n, frames, rng, L=1.0, speed=0.004, spin=0.03):
    p = rng.uniform(0, L, (n, 3))
    v = rng.normal(size=(n, 3)) * speed
    R = np.array([pin.exp3(rng.normal(size=3)) for _ in range(n)])
    W = np.array([pin.exp3(rng.normal(size=3) * spin) for _ in range(n)])
    for _ in range(frames):
        p = p + v
        out = (p < 0) | (p > L)
        v[out] *= -1
        p = np.clip(p, 0, L)
        R = R @ W
        yield R, p


def run_equal(shapes, frames, **kw):
    """Drive a coherent scene and the brute force over the same frames; the pairs seen."""
    scene = MovingObjectsScene(shapes)
    seen = coal_calls = candidates = 0
    for R, p in frames:
        scene.update(R, p)
        want = brute_force_pairs(shapes, R, p, **kw)
        assert np.array_equal(scene.colliding_pairs(), want)
        seen += len(want)
        coal_calls += scene.stats["coal_calls"]
        candidates += scene.stats["candidates"]
    return seen, coal_calls, candidates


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


def test_coherent_long_run_decides_almost_every_pair_itself():
    """Many frames, fast and slow movers: equal to coal; GJK's proofs settle ≥ 97 % of pairs."""
    rng = np.random.default_rng(7)
    shapes = polytopes(120, 0.07, rng)
    seen, coal_calls, candidates = run_equal(shapes, moving(120, 60, rng, speed=0.01, spin=0.1))
    assert seen > 200
    assert coal_calls <= 0.03 * candidates


def test_sizes_and_vertex_counts_mixed():
    rng = np.random.default_rng(8)
    radii = rng.uniform(0.01, 0.2, 80)
    shapes = [polytopes(1, r, rng, points=int(rng.integers(4, 120)))[0] for r in radii]
    seen, _, _ = run_equal(shapes, moving(80, 25, rng, speed=0.01))
    assert seen > 20


def test_teleporting_objects_reorder_the_grid():
    """Fresh random poses every frame (no coherence): the insertion sort's fallback, cold GJK."""
    rng = np.random.default_rng(9)
    shapes = polytopes(200, 0.05, rng)

    def frames():
        for _ in range(8):
            yield (np.array([pin.exp3(rng.normal(size=3)) for _ in range(200)]),
                   rng.uniform(0, 1, (200, 3)))

    seen, _, _ = run_equal(shapes, frames())
    assert seen > 10


def test_all_in_one_cell_and_far_apart():
    rng = np.random.default_rng(10)
    n = 40
    shapes = polytopes(n, 0.05, rng)
    R = np.array([pin.exp3(rng.normal(size=3)) for _ in range(n)])
    # all within one cell: every pair is a candidate, most overlap
    p = rng.uniform(0, 0.03, (n, 3))
    seen, _, candidates = run_equal(shapes, [(R, p)], cull=False)
    assert candidates == n * (n - 1) // 2 and seen > 100
    # far apart: spread over 1e9 m (cells clamped at the grid's edge), two pairs close together
    far = rng.uniform(-1e9, 1e9, (n, 3))
    far[1] = far[0] + [0.06, 0.0, 0.0]
    far[3] = far[2] + [0.2, 0.0, 0.0]
    far[5] = far[4] + [0.0, 0.001, 0.0]
    scene = MovingObjectsScene(shapes)
    scene.update(R, far)
    assert np.array_equal(scene.colliding_pairs(), brute_force_pairs(shapes, R, far))
    assert [4, 5] in scene.colliding_pairs().tolist()


def contact_scene(gap, rng):
    """Four pairs, each touching at ``gap`` along x (negative: overlapping), one pair a row:
    face-face, vertex-face (a tilted cube), vertex-face (a random polytope), edge-edge."""
    h = 0.05
    blob = polytopes(1, 0.05, rng)[0]
    shapes = [cube(h), cube(h), cube(h), cube(h), blob, cube(h), cube(h), cube(h)]
    tilt = pin.exp3(np.array([0.3, 0.2, 0.1]))
    yaw45, pitch45 = pin.exp3(np.array([0, 0, np.pi / 4])), pin.exp3(np.array([0, np.pi / 4, 0]))
    R = np.array([np.eye(3), np.eye(3), np.eye(3), tilt, np.eye(3), np.eye(3), yaw45, pitch45])
    low = np.asarray(shapes[3].points()) @ tilt.T
    low = low[low[:, 0].argmin()]  # the tilted cube's vertex farthest along −x
    tip = np.asarray(blob.points())
    tip = tip[tip[:, 0].argmax()]  # the polytope's vertex farthest along +x
    p = np.zeros((8, 3))
    p[1] = [2 * h + gap, 0.01, 0.02]
    p[2] = [0.0, 1.0, 0.0]
    p[3] = np.array([h + gap, 1.01, -0.01]) - low
    p[4] = np.array([-h - gap, 2.01, 0.005]) - tip
    p[5] = [0.0, 2.0, 0.0]
    p[6] = [0.0, 3.0, 0.0]
    p[7] = [2 * h * np.sqrt(2) + gap, 3.0, 0.0]
    return shapes, R, p


@pytest.mark.parametrize("gap", [0.0, 1e-9, -1e-9, 1e-7, -1e-7, 1e-6, -1e-6, 2e-6, 5e-6, -5e-6,
                                 2e-5, -2e-5, 1e-3, -1e-3])
def test_touching_and_near_touching_equal_coal(gap):
    """Contacts at gaps around coal's tolerance, the whole set-up turned and shifted rigidly."""
    shapes, R, p = contact_scene(gap, np.random.default_rng(11))
    frames = []
    for s in range(6):
        Q = pin.exp3(np.array([0.1 * s, 0.05 * s, 0.3 * s]))
        frames.append((Q @ R, p @ Q.T + 0.37 * s))
    seen, _, _ = run_equal(shapes, frames)
    if gap < -1e-6:
        assert seen == 4 * len(frames)
    if gap > 1e-5:
        assert seen == 0


def test_gjk_proofs_agree_with_coal_distance():
    """Each APART / COLLIDE answer of the kernel is backed by coal's distance by more than tol."""
    rng = np.random.default_rng(12)
    shapes = polytopes(2, 0.05, rng)
    V = np.zeros((2, 30, 3))
    for k, s in enumerate(shapes):
        V[k] = np.asarray(s.points())
    nV = np.array([30, 30])
    req, dreq = coal.CollisionRequest(), coal.DistanceRequest()
    told = {APART: 0, COLLIDE: 0, AMBIGUOUS: 0}
    IA, IB = np.zeros(4, dtype=np.int64), np.zeros(4, dtype=np.int64)
    W, T = np.zeros((4, 3)), np.zeros((4, 3))
    for _ in range(400):
        R = np.array([pin.exp3(rng.normal(size=3)) for _ in range(2)])
        p = np.array([[0.0, 0.0, 0.0], rng.normal(size=3)])
        p[1] *= rng.uniform(0.0, 0.11) / np.linalg.norm(p[1])
        st, _, _ = gjk_pair(V, nV, R, p, 0, 1, IA, IB, 0, TOL_ABS, W, T)
        Ta, Tb = coal.Transform3s(R[0], p[0]), coal.Transform3s(R[1], p[1])
        hit = coal.collide(shapes[0], Ta, shapes[1], Tb, req, coal.CollisionResult())
        dres = coal.DistanceResult()
        coal.distance(shapes[0], Ta, shapes[1], Tb, dreq, dres)
        told[st] += 1
        if st == APART:
            assert not hit and dres.min_distance > TOL_ABS * 0.999
        elif st == COLLIDE:
            assert hit and dres.min_distance < 0.0
    assert told[APART] > 50 and told[COLLIDE] > 50 and told[AMBIGUOUS] <= 4


def test_culled_brute_force_equals_full_brute_force():
    rng = np.random.default_rng(1)
    shapes = polytopes(60, 0.1, rng)
    R, p = next(moving(60, 1, rng))
    a = brute_force_pairs(shapes, R, p, cull=True)
    b = brute_force_pairs(shapes, R, p, cull=False)
    assert len(a) > 3 and np.array_equal(a, b)


def test_other_shapes_are_decided_by_coal():
    """Spheres, boxes, a capsule and a (non-convex) mesh among polytopes, moving: equal to coal."""
    rng = np.random.default_rng(13)
    # an L-shaped (non-convex) prism as a triangle mesh
    outline = np.array([[0, 0], [0.12, 0], [0.12, 0.04], [0.04, 0.04], [0.04, 0.12], [0, 0.12]]) - 0.04
    verts = [np.array([x, y, z]) for z in (-0.03, 0.03) for x, y in outline]
    tris = []
    for k in range(6):
        k2 = (k + 1) % 6
        tris += [(k, k2, 6 + k), (k2, 6 + k2, 6 + k)]
    tris += [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5), (6, 8, 7), (6, 9, 8), (6, 10, 9), (6, 11, 10)]
    mesh = coal.BVHModelOBBRSS()
    mesh.beginModel(len(tris), len(verts))
    for t in tris:
        mesh.addTriangle(verts[t[0]], verts[t[1]], verts[t[2]])
    mesh.endModel()
    shapes = [coal.Sphere(0.05), coal.Box(0.08, 0.1, 0.06), coal.Capsule(0.03, 0.1), mesh]
    shapes += polytopes(36, 0.05, rng)
    seen, coal_calls, _ = run_equal(shapes, moving(len(shapes), 30, rng, L=0.5, speed=0.01))
    assert seen > 10 and coal_calls > 0
    scene = MovingObjectsScene(shapes[:3])
    R = np.tile(np.eye(3), (3, 1, 1))
    scene.update(R, np.array([[0, 0, 0], [0.08, 0, 0], [1, 0, 0]], float))
    assert scene.colliding_pairs().tolist() == [[0, 1]]


def test_one_object_and_shared_geometry():
    rng = np.random.default_rng(14)
    one = MovingObjectsScene(polytopes(1, 0.1, rng))
    one.update(np.eye(3)[None], np.zeros((1, 3)))
    assert one.colliding_pairs().shape == (0, 2)
    s = polytopes(1, 0.1, rng)[0]
    scene = MovingObjectsScene([s, s, s])  # the same geometry object three times
    scene.update(np.tile(np.eye(3), (3, 1, 1)), np.array([[0, 0, 0], [0.1, 0, 0], [0.5, 0, 0]], float))
    assert scene.colliding_pairs().tolist() == [[0, 1]]
    # read-only, float32 and integer poses are taken as they are
    R3 = np.broadcast_to(np.eye(3, dtype=np.float32), (3, 3, 3))
    scene.update(R3, np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]]))
    assert scene.colliding_pairs().shape == (0, 2)
    p_ro = np.array([[0, 0, 0], [0.1, 0, 0], [0.5, 0, 0]], float)
    p_ro.flags.writeable = False
    scene.update(np.tile(np.eye(3), (3, 1, 1)), p_ro)
    assert scene.colliding_pairs().tolist() == [[0, 1]]
    # coincident objects (the same pose: no centre line to start GJK along), then apart again
    scene.update(np.tile(np.eye(3), (3, 1, 1)), np.zeros((3, 3)))
    assert scene.colliding_pairs().tolist() == [[0, 1], [0, 2], [1, 2]]
    scene.update(np.tile(np.eye(3), (3, 1, 1)), np.array([[0, 0, 0], [0.3, 0, 0], [0.6, 0, 0]], float))
    assert scene.colliding_pairs().shape == (0, 2)


def test_bad_inputs():
    with pytest.raises(InvalidArgument, match="unknown method 'octree'; use one of coherent"):
        MovingObjectsScene([coal.Sphere(0.1)], method="octree")
    with pytest.raises(InvalidArgument, match="at least one object"):
        MovingObjectsScene([])
    for method in ("coherent", "DynamicAABBTree"):
        scene = MovingObjectsScene([coal.Sphere(0.1)] * 2, method=method)
        with pytest.raises(InvalidArgument, match=r"poses must be R \(2, 3, 3\) and p \(2, 3\)"):
            scene.update(np.eye(3), np.zeros(3))
        with pytest.raises(InvalidArgument, match=r"poses must be .* got \(2, 3, 3\) and \(3, 3\)"):
            scene.update(np.tile(np.eye(3), (2, 1, 1)), np.zeros((3, 3)))
        with pytest.raises(InvalidArgument, match="NaN"):
            scene.update(np.tile(np.eye(3), (2, 1, 1)), np.full((2, 3), np.nan))
        R = np.tile(np.eye(3), (2, 1, 1))
        R[1, 2, 2] = np.inf
        with pytest.raises(InvalidArgument, match="NaN or infinite"):
            scene.update(R, np.zeros((2, 3)))
        scene.update(np.tile(np.eye(3), (2, 1, 1)), np.array([[0, 0, 0], [0.1, 0, 0]], float))
        assert scene.colliding_pairs().tolist() == [[0, 1]]  # a refused update left it usable
