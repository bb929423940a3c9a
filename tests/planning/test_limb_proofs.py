"""The GJK proofs that spare coal (polytopes around the geometries, boxes around the world's
voxel chunks) and the start/goal fast path answer exactly what coal and the full check answer."""

from __future__ import annotations

import coal
import numpy as np
import pytest
from scipy.spatial import ConvexHull

from passo.collision.compiled_sphere_check import hull_vertices
from passo.planning.benchmark.problems import ARM_GOAL, ARM_START, arm_box, arm_box_mesh


@pytest.fixture(scope="module", params=["boxes", "meshes"])
def setup(request):
    bp = arm_box() if request.param == "boxes" else arm_box_mesh()
    return bp.problem.is_valid.__self__


def _mesh(v: np.ndarray) -> coal.BVHModelOBBRSS:
    """The hull of ``v`` as a coal triangle mesh."""
    tri = ConvexHull(v).simplices
    mesh = coal.BVHModelOBBRSS()
    mesh.beginModel(len(tri), len(v))
    mesh.addVertices(v)
    mesh.addTriangles(tri.astype(np.int64))
    mesh.endModel()
    return mesh


def _inside(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    eq = ConvexHull(vertices).equations
    return np.all(points @ eq[:, :3].T + eq[:, 3] <= 1e-9, axis=1)


def test_polytopes_contain_their_shapes() -> None:
    rng = np.random.default_rng(0)
    box = coal.Box(0.2, 0.1, 0.4)
    u = rng.uniform(-1, 1, (2000, 3))
    assert np.all(_inside(u * np.array([0.1, 0.05, 0.2]), hull_vertices(box)))
    cyl = coal.Cylinder(0.05, 0.3)
    a = rng.uniform(0, 2 * np.pi, 2000)
    rim = np.c_[0.05 * np.cos(a), 0.05 * np.sin(a), rng.uniform(-0.15, 0.15, 2000)]
    assert np.all(_inside(rim, hull_vertices(cyl)))
    # a mesh: every vertex inside (or on) its polytope; a sphere has none
    v = rng.normal(size=(200, 3))
    assert np.all(_inside(v, hull_vertices(_mesh(v))))
    assert hull_vertices(coal.Sphere(0.1)) is None


def test_proofs_change_no_answer(setup, monkeypatch) -> None:
    """The sphere check with the GJK proofs answers as with every deferred item sent to coal
    (proofs switched off: no polytopes, no world chunks), on states near the box and random."""
    rng = np.random.default_rng(4)
    sp = setup.space
    s, g = np.asarray(ARM_START, float), np.asarray(ARM_GOAL, float)
    t = rng.random(1500)
    x = np.concatenate([sp.sample_uniform(rng, 1500), sp.enforce_bounds(
        s + t[:, None] * (g - s) + rng.normal(0.0, 0.15, (1500, sp.dim)))])
    c = setup.spheres.compiled
    import passo.collision.compiled_sphere_check as C

    seen = {"items": 0, "kept": 0}
    real = C._hulls_apart

    def counting(items_i, items_f, n, *args):
        kept = real(items_i, items_f, n, *args)
        seen["items"] += n
        seen["kept"] += kept
        return kept

    monkeypatch.setattr(C, "_hulls_apart", counting)
    with_proofs = setup.check_batch_touching(x)
    assert seen["kept"] < seen["items"]  # the proofs settled some items
    assert c._convex[:-1].all()  # boxes, and meshes of boxes: convex solids (overlap proofs)
    small = [setup.check_batch_touching(x[i:i + 3]) for i in range(0, 300, 3)]
    n, chunks, grid_n = c._hull_n.copy(), c._chunks, setup.pair_grid._hull_n.copy()
    try:
        c._hull_n[:] = 0
        c._chunks = (np.full((0, 0, 0), -1, dtype=np.int64), *chunks[1:])
        setup.pair_grid._hull_n[:] = 0
        coal_only = setup.check_batch_touching(x)
    finally:
        c._hull_n[:], c._chunks, setup.pair_grid._hull_n[:] = n, chunks, grid_n
    assert with_proofs[0].any() and (~with_proofs[0]).any()
    assert np.array_equal(with_proofs[0], coal_only[0])
    assert np.array_equal(with_proofs[1], coal_only[1])
    assert np.array_equal(np.concatenate([m for m, _ in small]), coal_only[0][:300])


def test_start_goal_fast_path_is_the_full_check(setup) -> None:
    """Where the fast path accepts start and goal (pairs no joint moves free at set-up, the
    planning check free), the full check and the check with the margin accept them too."""
    assert setup.static_free
    rng = np.random.default_rng(9)
    x = setup.space.sample_uniform(rng, 400)
    fast = setup.valid_spheres(x)
    full = np.array([setup.full.is_free(q) for q in setup.to_q(x)])
    assert fast.any() and not np.any(fast & ~full)
    assert not np.any(fast & ~setup.valid_exact(x))
    setup.problem(ARM_START, ARM_GOAL)  # accepted (free with the margin)


def test_climbing_gjk_proves_only_true_separations() -> None:
    """gjk_apart (supports by hill climbing over the hull's edges) on random polytopes in
    random poses: every pair it proves apart is farther than tol by coal's distance, and it
    proves most of the pairs that are clearly apart."""
    from scipy.spatial.transform import Rotation

    from passo.collision._sphere_kernels import gjk_apart
    from passo.collision.compiled_sphere_check import polytope_graph

    rng = np.random.default_rng(3)
    G, m = 2, 120
    V, nV = np.zeros((G, m, 3)), np.zeros(G, dtype=np.int64)
    shapes = []
    for g in range(G):
        pts = rng.normal(size=(300, 3)) * rng.uniform(0.02, 0.1, 3)
        h = pts[ConvexHull(pts).vertices][:m]
        h = h[ConvexHull(h).vertices]
        V[g, :len(h)], nV[g] = h, len(h)
        shapes.append(_mesh(h))
    aoff, adj = polytope_graph(V, nV)
    tol, proved, clear = 0.005, 0, 0
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    for _ in range(400):
        R = Rotation.random(2, random_state=rng).as_matrix()
        p = np.stack([np.zeros(3), rng.uniform(-0.25, 0.25, 3)])
        IA, IB = np.zeros(4, dtype=np.int64), np.zeros(4, dtype=np.int64)
        apart, _ = gjk_apart(V, aoff, adj, R, p, 0, 1, tol, IA, IB, 0, np.empty((4, 3)))
        res.clear()
        d = coal.distance(shapes[0], coal.Transform3s(R[0], p[0]), shapes[1],
                          coal.Transform3s(R[1], p[1]), req, res)
        if apart:
            assert d > tol
            proved += 1
        clear += d > 2 * tol
    assert proved > 0.9 * clear


def test_point_triangle_distance() -> None:
    """The proofs' point-triangle distance against a dense sampling of the
    triangle (every Voronoi region: vertices, edges, face)."""
    from passo.collision._sphere_kernels import _point_triangle_d2

    rng = np.random.default_rng(8)
    u, v = np.meshgrid(np.linspace(0, 1, 301), np.linspace(0, 1, 301))
    keep = u + v <= 1
    bary = np.stack([1 - u[keep] - v[keep], u[keep], v[keep]], axis=1)
    for _ in range(60):
        T = rng.normal(size=(1, 1, 3, 3))
        p = rng.normal(size=3) * 1.5
        pts = bary @ T[0, 0]
        sampled = float(np.min(np.linalg.norm(pts - p, axis=1)))
        exact = float(np.sqrt(_point_triangle_d2(p[0], p[1], p[2], T, 0, 0)))
        edge = float(np.max(np.linalg.norm(T[0, 0] - np.roll(T[0, 0], 1, axis=0), axis=1)))
        assert exact <= sampled + 1e-12
        assert sampled - exact <= edge / 300 + 1e-9
