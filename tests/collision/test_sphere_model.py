"""The sphere model covers every collision geometry: no point of a solid outside all spheres."""

from __future__ import annotations

import coal
import numpy as np
import pytest
import trimesh

from passo.collision.sphere_model import SphereModel, SphereModelOptions, cover_shape
from passo.errors import InvalidArgument


def _inside_points(geom, rng, n=4000):
    """Points of the solid (interior and surface) in the shape's frame."""
    u = rng.uniform(-1, 1, (n, 3))
    if isinstance(geom, coal.Box):
        h = np.asarray(geom.halfSide)
        corners = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]) * h
        return np.vstack([u * h, np.sign(u) * h, corners])
    if isinstance(geom, coal.Sphere):
        d = u / np.linalg.norm(u, axis=1, keepdims=True)
        return d * geom.radius * rng.uniform(0, 1, (n, 1)) ** (1 / 3)
    if isinstance(geom, (coal.Cylinder, coal.Capsule)):
        r, h = geom.radius, geom.halfLength
        ang = rng.uniform(0, 2 * np.pi, n)
        rad = r * np.sqrt(rng.uniform(0, 1, n))
        rad[: n // 2] = r  # half on the mantle
        z = rng.uniform(-h, h, n)
        z[:50] = h
        pts = np.column_stack([rad * np.cos(ang), rad * np.sin(ang), z])
        if isinstance(geom, coal.Capsule):
            cap = u / np.linalg.norm(u, axis=1, keepdims=True) * r
            up = np.array([0.0, 0.0, h])
            pts = np.vstack([pts, cap + up, cap - up])
        return pts
    v = np.asarray(geom.vertices())
    m = trimesh.convex.convex_hull(v)
    surf = m.sample(n, seed=int(rng.integers(1 << 30)))
    inner = v.mean(axis=0) + (surf - v.mean(axis=0)) * rng.uniform(0, 1, (n, 1))
    return np.vstack([v, surf, inner])


def _covered(points, spheres):
    d = np.linalg.norm(points[:, None, :] - spheres[None, :, :3], axis=2)
    return np.any(d <= spheres[None, :, 3] + 1e-12, axis=1)


SHAPES = [
    coal.Box(0.1, 0.06, 0.02), coal.Box(0.3, 0.02, 0.02), coal.Box(0.01, 0.01, 0.01),
    coal.Sphere(0.03), coal.Cylinder(0.02, 0.14), coal.Cylinder(0.05, 0.01),
    coal.Capsule(0.02, 0.1),
]


@pytest.mark.parametrize("geom", SHAPES, ids=lambda g: type(g).__name__)
@pytest.mark.parametrize("max_spheres", [1, 4, 12])
def test_primitives_are_covered(geom, max_spheres):
    s = cover_shape(geom, SphereModelOptions(max_spheres=max_spheres))
    assert 1 <= len(s) <= max(max_spheres, 2)
    pts = _inside_points(geom, np.random.default_rng(0))
    assert _covered(pts, s).all()


def test_every_link_of_every_robot_is_covered(toy_robot, robovie, mini):
    rng = np.random.default_rng(1)
    for robot in (toy_robot, robovie, mini):
        sm = SphereModel.from_robot(robot)
        for gi, g in enumerate(robot.collision_model.geometryObjects):
            pts = _inside_points(g.geometry, rng, 1500)
            pts = pts @ g.placement.rotation.T + g.placement.translation  # joint frame
            mine = sm.geometry == gi
            spheres = np.column_stack([sm.center_joint[mine], sm.radius[mine]])
            assert _covered(pts, spheres).all(), (robot.name, g.name)


def test_mesh_link_is_covered_and_not_wildly_loose(toy_robot):
    sm = SphereModel.from_robot(toy_robot)
    head = sm.link_names.index("head")
    r = sm.radius[sm.link == head]
    assert len(r) > 1 and r.max() < 0.08  # the head mesh is 0.10 × 0.10 × 0.12


def test_link_frame_centres(toy_robot):
    import pinocchio as pin

    model = toy_robot.model
    sm = SphereModel.from_robot(toy_robot)
    c_link = sm.centers_in_link_frame(model)
    data = model.createData()
    q = toy_robot.q_standing
    pin.framesForwardKinematics(model, data, q)
    for s in range(0, len(sm), 7):
        f = int(sm.link_frame[sm.link[s]])
        a = data.oMf[f].act(c_link[s])
        b = data.oMi[int(sm.joint[s])].act(sm.center_joint[s])
        assert np.allclose(a, b)


def test_link_bounds_contain_the_spheres(robovie):
    sm = SphereModel.from_robot(robovie)
    joint, centre, rad = sm.link_bounds()
    for li in range(len(sm.link_names)):
        mine = sm.link == li
        reach = np.linalg.norm(sm.center_joint[mine] - centre[li], axis=1) + sm.radius[mine]
        assert reach.max() <= rad[li] + 1e-12
        assert np.all(sm.joint[mine] == joint[li])


def test_bad_options():
    with pytest.raises(InvalidArgument):
        SphereModelOptions(max_spheres=0)
    with pytest.raises(InvalidArgument):
        SphereModelOptions(margin=-0.1)


def _bvh(mesh: trimesh.Trimesh) -> coal.BVHModelOBBRSS:
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(mesh.faces), len(mesh.vertices))
    bvh.addVertices(np.asarray(mesh.vertices, dtype=float))
    bvh.addTriangles(np.asarray(mesh.faces, dtype=np.int64))
    bvh.endModel()
    return bvh


@pytest.mark.parametrize("surface_spheres", [1, 8, 48])
def test_surface_cover_covers_every_triangle_and_hugs_concave_meshes(surface_spheres):
    # an annulus (concave: its hull fills the hole) of large, coarse triangles
    ring = trimesh.creation.annulus(r_min=0.08, r_max=0.1, height=0.03, sections=24)
    geom = _bvh(ring)
    opts = SphereModelOptions(mesh_cover="surface", surface_spheres=surface_spheres)
    s = cover_shape(geom, opts)
    pts = np.vstack([ring.vertices, ring.sample(6000, seed=1),
                     ring.vertices[ring.edges].mean(axis=1)])
    assert _covered(pts, s).all(), "a point of the mesh surface outside every sphere"
    if surface_spheres == 48:  # tighter than the hull's cover: the hole stays free
        assert not _covered(np.zeros((1, 3)), s).any()
        assert _covered(np.zeros((1, 3)), cover_shape(geom, SphereModelOptions())).any()


def test_surface_cover_options():
    with pytest.raises(InvalidArgument, match="mesh_cover"):
        SphereModelOptions(mesh_cover="volume")
    with pytest.raises(InvalidArgument, match="surface_spheres"):
        SphereModelOptions(surface_spheres=0)
