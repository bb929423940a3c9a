"""An automatic, conservative sphere model of a robot's collision geometry.

Every collision geometry of every link is covered by a few spheres: the union of the spheres
contains the whole solid, so a configuration whose spheres touch nothing is free under the
exact check too (the converse need not hold). Spheres are the cheapest shape to test in batch:
sphere–sphere is one distance, sphere–world is one look-up in a distance field.

How each shape is covered (``r`` radius, ``h`` half-length, ``d`` spacing of the centres):

* sphere: itself;
* cylinder and capsule: centres on the axis every ``d ≈ r``, each of radius ``√(r² + (d/2)²)``
  (a point of the solid is within ``r`` of the axis and within ``d/2`` of a centre along it);
* box: cut into near-cubic sub-boxes, each inside its circumscribed sphere;
* mesh, convex, anything else: the grid cells of edge ``s`` that can meet the shape's convex
  hull (``max_j(n_j·c − b_j) ≤ (√3/2)s`` over the hull's facets) are grouped by k-means; each
  sphere's radius reaches every corner of its cells, so it contains them, and the cells contain
  the hull. Shapes whose vertices are unknown use coal's local AABB as the hull.

Spheres are stored in the frame of the geometry's parent *joint* (the frame pinocchio's FK
places), with the link each belongs to; :meth:`SphereModel.centers_in_link_frame` gives them in
the link frame. The covering is written here because no library builds conservative sphere
trees for pinocchio geometry (cf. Hubbard 1996; Bradshaw & O'Sullivan 2004, which are
approximate, not covering).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import coal
import numpy as np
import pinocchio as pin
from scipy.cluster.vq import kmeans2, vq
from scipy.spatial import ConvexHull, QhullError

from passo.errors import InvalidArgument, RobotError

MESH_COVERS = ("hull", "surface")


@dataclass(frozen=True)
class SphereModelOptions:
    """How finely the geometry is covered.

    Attributes:
        max_spheres: spheres per geometry at most (boxes, meshes, long cylinders).
        mesh_cells: grid cells along a mesh's longest extent (finer: tighter, slower to build).
        margin: added to every radius [m] (extra clearance).
        seed: seed of the k-means initialization (same seed, same model).
        mesh_cover: ``"hull"`` covers a mesh's convex hull (the solid and more);
            ``"surface"`` covers its triangles (what coal's mesh tests see: a mesh is a
            triangle surface to coal), much tighter around concave links.
        surface_spheres: spheres per mesh with ``mesh_cover="surface"``.
    """

    max_spheres: int = 12
    mesh_cells: int = 12
    margin: float = 0.0
    seed: int = 0
    mesh_cover: str = "hull"
    surface_spheres: int = 48

    def __post_init__(self) -> None:
        if self.mesh_cover not in MESH_COVERS:
            raise InvalidArgument(f"mesh_cover must be one of {', '.join(MESH_COVERS)}, "
                                  f"got {self.mesh_cover!r}")
        if self.surface_spheres < 1:
            raise InvalidArgument(f"surface_spheres must be ≥ 1, got {self.surface_spheres}")
        if self.max_spheres < 1:
            raise InvalidArgument(f"max_spheres must be ≥ 1, got {self.max_spheres}")
        if self.mesh_cells < 2:
            raise InvalidArgument(f"mesh_cells must be ≥ 2, got {self.mesh_cells}")
        if not (np.isfinite(self.margin) and self.margin >= 0):
            raise InvalidArgument(f"margin must be ≥ 0 [m], got {self.margin}")


# --- covering one shape, in the shape's own frame ------------------------------------------


def _axis_chain(radius: float, half_length: float, max_spheres: int) -> np.ndarray:
    """Spheres on the z axis covering a cylinder (or capsule core) of ``radius``, ``±half_length``."""
    length = 2.0 * half_length
    n = int(np.clip(np.ceil(length / max(radius, 1e-9)), 1, max_spheres))
    d = length / n
    z = -half_length + d * (np.arange(n) + 0.5)
    rho = np.sqrt(radius**2 + (d / 2) ** 2)
    return np.column_stack([np.zeros(n), np.zeros(n), z, np.full(n, rho)])


def _capsule(radius: float, half_length: float, max_spheres: int) -> np.ndarray:
    """Spheres covering a capsule: centres on the segment incl. both ends, ``√(r² + (d/2)²)``."""
    n = int(np.clip(np.ceil(2 * half_length / max(radius, 1e-9)) + 1, 2, max(2, max_spheres)))
    z = np.linspace(-half_length, half_length, n)
    d = 2 * half_length / (n - 1)
    rho = np.sqrt(radius**2 + (d / 2) ** 2)
    return np.column_stack([np.zeros(n), np.zeros(n), z, np.full(n, rho)])


def _box(half: np.ndarray, max_spheres: int) -> np.ndarray:
    """Circumscribed spheres of near-cubic sub-boxes of a box with half-sides ``half``."""
    size = 2.0 * np.asarray(half, dtype=float)
    # the largest cube edge t whose grid ceil(size/t) has at most max_spheres cells
    t = float(size.max())
    for cand in np.sort(np.concatenate([size / k for k in range(1, max_spheres + 1)]))[::-1]:
        if np.prod(np.maximum(np.ceil(size / cand - 1e-9), 1)) > max_spheres:
            break
        t = float(cand)
    n = np.maximum(np.ceil(size / t - 1e-9), 1).astype(int)
    cell = size / n
    axes = [-size[k] / 2 + cell[k] * (np.arange(n[k]) + 0.5) for k in range(3)]
    c = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    rho = 0.5 * float(np.linalg.norm(cell))
    return np.column_stack([c, np.full(len(c), rho)])


def _hull_cells(points: np.ndarray, cells: int, max_spheres: int, seed: int) -> np.ndarray:
    """Cover the convex hull of ``points`` by k-means groups of grid cells (see module doc)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    ext = float((hi - lo).max())
    if ext <= 0:
        return np.array([[*lo, 1e-6]])
    s = ext / cells
    n = np.maximum(np.ceil((hi - lo) / s), 1).astype(int)
    axes = [lo[k] + s * (np.arange(n[k]) + 0.5) for k in range(3)]
    centres = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    try:
        hull = ConvexHull(points, qhull_options="QJ")
        eq = hull.equations  # n·x + b ≤ 0 inside, |n| = 1
        reach = np.max(centres @ eq[:, :3].T + eq[:, 3], axis=1)
        centres = centres[reach <= 0.5 * np.sqrt(3) * s + 1e-12]
    except (QhullError, ValueError):
        pass  # flat or degenerate: keep every cell of the bounding box (still covering)
    k = int(min(max_spheres, len(centres)))
    if k == 1:
        labels = np.zeros(len(centres), dtype=int)
        means = centres.mean(axis=0, keepdims=True)
    else:
        means, labels = kmeans2(centres, k, minit="++", seed=np.random.default_rng(seed))
    corners = np.array([[i, j, m] for i in (-1, 1) for j in (-1, 1) for m in (-1, 1)]) * (s / 2)
    out = []
    for g in range(len(means)):
        mine = centres[labels == g]
        if len(mine) == 0:
            continue
        c = mine.mean(axis=0)
        pts = (mine[:, None, :] + corners[None]).reshape(-1, 3)
        out.append([*c, float(np.linalg.norm(pts - c, axis=1).max())])
    return np.array(out)


def _surface_cover(vertices: np.ndarray, faces: np.ndarray, cells: int, k: int,
                   seed: int) -> np.ndarray:
    """Cover the triangles of a mesh: split them until every edge is at most 1/cells of the
    extent (trimesh), group them by k-means on their centroids; each group's sphere (centred
    on its corners' mean) contains all its triangles' corners, hence, a ball being convex,
    the triangles."""
    import trimesh

    ext = float(np.ptp(vertices, axis=0).max())
    if ext <= 0 or len(faces) == 0:
        return _hull_cells(vertices, cells, k, seed)
    v, f = trimesh.remesh.subdivide_to_size(vertices, faces, max_edge=ext / cells, max_iter=40)
    centroid = v[f].mean(axis=1)
    k = int(min(k, len(centroid)))
    if k == 1:
        labels = np.zeros(len(f), dtype=int)
    else:  # means from a subsample (speed); every triangle then joins its nearest mean
        rng = np.random.default_rng(seed)
        sub = centroid[rng.choice(len(centroid), min(len(centroid), 1500), replace=False)]
        means, _ = kmeans2(sub, k, minit="++", seed=rng)
        labels, _ = vq(centroid, means)
    used = np.unique(labels)
    lab = np.repeat(labels, 3)  # the group of each triangle corner
    pts = v[f.reshape(-1)]
    cnt = np.bincount(lab, minlength=k).astype(float)
    c = np.stack([np.bincount(lab, pts[:, i], minlength=k) for i in range(3)], axis=1)
    c = c / np.maximum(cnt, 1)[:, None]
    r = np.zeros(k)
    np.maximum.at(r, lab, np.linalg.norm(pts - c[lab], axis=1))
    return np.column_stack([c[used], r[used]])


def shape_triangles(geom: Any) -> np.ndarray | None:
    """``(T, 3)`` vertex indices of a mesh's (``BVHModel``) triangles, or ``None``."""
    n = int(getattr(geom, "num_tris", 0) or 0)
    if n == 0 or not hasattr(geom, "tri_indices"):
        return None
    t = geom.tri_indices
    return np.array([[t(i)[0], t(i)[1], t(i)[2]] for i in range(n)], dtype=np.int64)


def shape_vertices(geom: Any) -> np.ndarray | None:
    """Vertices of a mesh (``BVHModel``) or convex geometry in its frame, or ``None``.

    pinocchio has already applied the URDF's mesh scale to a mesh's vertices.
    """
    for getter in ("vertices", "points"):
        if hasattr(geom, getter):
            v = np.asarray(getattr(geom, getter)(), dtype=float).reshape(-1, 3)
            if len(v):
                return v
    return None


def cover_shape(geom: Any, options: SphereModelOptions) -> np.ndarray:
    """``(K, 4)`` spheres (centre, radius) covering one coal shape, in the shape's frame."""
    m = options.max_spheres
    swept = float(geom.getSweptSphereRadius()) if hasattr(geom, "getSweptSphereRadius") else 0.0
    if isinstance(geom, coal.Sphere):
        s = np.array([[0.0, 0.0, 0.0, geom.radius]])
    elif isinstance(geom, coal.Capsule):
        s = _capsule(geom.radius, geom.halfLength, m)
    elif isinstance(geom, coal.Cylinder):
        s = _axis_chain(geom.radius, geom.halfLength, m)
    elif isinstance(geom, coal.Box):
        s = _box(np.asarray(geom.halfSide), m)
    else:
        v = shape_vertices(geom)
        if v is None:  # ellipsoid, cone, …: coal's local AABB bounds the shape
            geom.computeLocalAABB()
            aabb = geom.aabb_local
            lo, hi = np.asarray(aabb.min_), np.asarray(aabb.max_)
            if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
                raise RobotError(
                    f"cannot cover an unbounded {type(geom).__name__} geometry with spheres; "
                    "give the link a box, cylinder, sphere or mesh collision shape"
                )
            v = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        tri = shape_triangles(geom) if options.mesh_cover == "surface" else None
        if tri is not None:
            s = _surface_cover(v, tri, options.mesh_cells, options.surface_spheres, options.seed)
        else:
            s = _hull_cells(v, options.mesh_cells, m, options.seed)
    s = s.copy()
    s[:, 3] += swept + options.margin
    return s


# --- the whole robot -----------------------------------------------------------------------


@dataclass(frozen=True)
class SphereModel:
    """Spheres covering every collision geometry of a robot.

    Attributes:
        center_joint: ``(S, 3)`` sphere centres in their parent joint's frame [m].
        radius: ``(S,)`` radii [m].
        joint: ``(S,)`` pinocchio joint index each sphere moves with.
        link: ``(S,)`` index into :attr:`link_names`.
        geometry: ``(S,)`` index of the covered geometry in the collision model.
        link_names: the links that carry geometry.
        link_frame: ``(L,)`` pinocchio frame index of each link.
    """

    center_joint: np.ndarray
    radius: np.ndarray
    joint: np.ndarray
    link: np.ndarray
    geometry: np.ndarray
    link_names: tuple[str, ...]
    link_frame: np.ndarray

    @classmethod
    def from_robot(cls, robot: Any, options: SphereModelOptions | None = None) -> SphereModel:
        """Cover ``robot.collision_model`` (any object with ``model`` and ``collision_model``)."""
        return cls.from_models(robot.model, robot.collision_model, options)

    @classmethod
    def from_models(
        cls, model: pin.Model, geom_model: pin.GeometryModel, options: SphereModelOptions | None = None
    ) -> SphereModel:
        opts = options or SphereModelOptions()
        centres, radii, joints, links, geoms = [], [], [], [], []
        link_names: list[str] = []
        link_frames: list[int] = []
        for gi, g in enumerate(geom_model.geometryObjects):
            name = model.frames[g.parentFrame].name
            if name not in link_names:
                link_names.append(name)
                link_frames.append(int(g.parentFrame))
            s = cover_shape(g.geometry, opts)
            p = g.placement
            centres.append(s[:, :3] @ p.rotation.T + p.translation)
            radii.append(s[:, 3])
            joints.append(np.full(len(s), g.parentJoint))
            links.append(np.full(len(s), link_names.index(name)))
            geoms.append(np.full(len(s), gi))
        if not centres:
            raise RobotError("the robot has no collision geometry to cover with spheres")
        return cls(
            np.concatenate(centres), np.concatenate(radii), np.concatenate(joints).astype(np.int64),
            np.concatenate(links).astype(np.int64), np.concatenate(geoms).astype(np.int64),
            tuple(link_names), np.asarray(link_frames, dtype=np.int64),
        )

    def __len__(self) -> int:
        return len(self.radius)

    def centers_in_link_frame(self, model: pin.Model) -> np.ndarray:
        """``(S, 3)`` centres in each sphere's link frame (``frame.placement⁻¹ · c``)."""
        out = np.empty_like(self.center_joint)
        for li, f in enumerate(self.link_frame):
            sel = self.link == li
            M = model.frames[int(f)].placement
            out[sel] = (self.center_joint[sel] - M.translation) @ M.rotation
        return out

    def link_bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per link one sphere around all its spheres: ``(joint (L,), centre (L,3), radius (L,))``.

        Used to cull link pairs before testing their spheres. The bound is taken around the
        mean centre: ``R = max_i |c_i − c̄| + r_i``.
        """
        L = len(self.link_names)
        joint = np.empty(L, dtype=np.int64)
        centre = np.empty((L, 3))
        rad = np.empty(L)
        for li in range(L):
            sel = self.link == li
            js = np.unique(self.joint[sel])
            if len(js) != 1:  # pinocchio attaches a link to one joint
                raise RobotError(f"link {self.link_names[li]!r} has geometry on several joints")
            c = self.center_joint[sel].mean(axis=0)
            joint[li], centre[li] = js[0], c
            rad[li] = float(np.max(np.linalg.norm(self.center_joint[sel] - c, axis=1) + self.radius[sel]))
        return joint, centre, rad
