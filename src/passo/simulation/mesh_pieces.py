"""A world mesh as convex pieces MuJoCo can collide, whatever the mesh is made of.

MuJoCo collides every mesh as its convex hull, and a building's collision mesh is rarely a set
of closed convex solids: Willow Garage's is 3 561 connected pieces, 3 423 of them flat (walls
and floors as single quads), some a single triangle or a sliver. :func:`convex_pieces` turns
any triangle soup a voxelizer accepts into point sets whose hulls approximate it:

- each connected component is measured by the singular values of its centred vertices
  (its extents along its principal axes): a component thinner than ``eps`` in two
  directions (a point, an edge, a needle) is skipped and counted;
- a component that is convex as it is — a closed solid with the volume of its hull, or a
  flat polygon with the area of its 2D hull (a wall quad) — is one piece;
- a flat component that is not convex (a wall with a door, a floor round a stairwell) is cut
  into convex polygons along its own edges (:func:`flat_convex_parts`), each one piece (up to
  ``MAX_MERGED_FACES`` faces; a larger one is clipped into cells as below);
- any other component is clipped exactly into the cells of a ``cell`` [m] grid (its triangles
  split by the grid planes, :func:`split_triangles`) and each (component, cell) patch is one
  piece (concavities narrower than a cell get filled; a face on a grid plane belongs to the
  cell behind it, so a solid's side on a cell border is no piece of its own);
- a flat piece (thinner than ``eps`` along its normal) is given ``thickness`` [m] across
  its plane, half on each side, so it has a hull MuJoCo can build;
- with a ``region`` (the walk's xy box) only components reaching into it are kept, and the
  clipped ones are cut at its border: a building is imported where the robot walks.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
import trimesh
from scipy.spatial import ConvexHull, QhullError

EPS_M = 1e-4  # thinner than this [m] counts as flat (far below any voxel size)
MAX_MERGED_FACES = 1000  # larger flat components (a finely meshed floor) go to the cells: the
# greedy merge takes a 2D hull per neighbouring pair, quadratic in the faces of a growing part


@dataclass
class PieceStats:
    """What :func:`convex_pieces` made of a mesh."""

    whole: int = 0  # convex components kept as they are
    flat_parts: int = 0  # convex polygons of flat components that are not convex
    clipped: int = 0  # pieces from components clipped into cells
    thickened: int = 0  # flat pieces given a thickness
    skipped: int = 0  # points, edges, needles (no area)
    pieces: list[np.ndarray] = field(default_factory=list)

    def as_dict(self) -> dict[str, int]:
        return {"whole": self.whole, "flat_parts": self.flat_parts, "clipped": self.clipped, "thickened": self.thickened,
                "skipped_degenerate": self.skipped}


def _principal(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Extents [m] along the principal axes (largest first) and those axes (rows)."""
    c = pts - pts.mean(axis=0)
    _, _, vt = np.linalg.svd(c, full_matrices=False)
    proj = c @ vt.T
    ext = proj.max(axis=0) - proj.min(axis=0)
    if ext.size < 3:
        ext = np.r_[ext, np.zeros(3 - ext.size)]
        vt = np.vstack([vt, np.zeros((3 - len(vt), 3))])
    return ext, vt


def _solid(pts: np.ndarray, thickness: float, stats: PieceStats) -> np.ndarray | None:
    """``pts`` as a point set with a volume, or ``None`` when it has no area."""
    if len(pts) < 3:
        stats.skipped += 1
        return None
    ext, axes = _principal(pts)
    if ext[1] < EPS_M:
        stats.skipped += 1
        return None
    if ext[2] < EPS_M:
        normal = np.cross(axes[0], axes[1])
        normal /= np.linalg.norm(normal)
        stats.thickened += 1
        return np.vstack([pts + 0.5 * thickness * normal, pts - 0.5 * thickness * normal])
    return pts


def _is_convex(comp: trimesh.Trimesh) -> bool:
    """A closed solid with its hull's volume, or a flat polygon with its 2D hull's area (2 %)."""
    pts = np.asarray(comp.vertices)
    ext, axes = _principal(pts)
    if ext[1] < EPS_M:
        return False
    try:
        if ext[2] < EPS_M:
            hull_area = ConvexHull((pts - pts.mean(axis=0)) @ axes[:2].T).volume  # 2D: area
            return bool(hull_area > 0 and comp.area >= 0.98 * hull_area)
        if not comp.is_watertight:
            return False
        hull_volume = ConvexHull(pts).volume
    except QhullError:
        return False
    return bool(hull_volume > 0 and abs(comp.volume) >= 0.98 * hull_volume)


def _hull_area(pts2: np.ndarray) -> float:
    try:
        return float(ConvexHull(pts2).volume)  # in 2D, the "volume" is the area
    except QhullError:
        return 0.0


def flat_convex_parts(comp: trimesh.Trimesh) -> list[np.ndarray]:
    """A flat component's faces grouped into convex polygons (as face index arrays).

    Greedy merging in the manner of Hertel and Mehlhorn (1983): neighbouring groups (faces
    sharing an edge) are joined, longest shared edge first, while the union stays convex —
    its area equals the area of its 2D hull. A wall with a door becomes a few rectangles
    instead of a grid of cells, and the door stays open.
    """
    pts = np.asarray(comp.vertices)
    _, axes = _principal(pts)
    xy = (pts - pts.mean(axis=0)) @ axes[:2].T
    faces = np.asarray(comp.faces)
    parent = np.arange(len(faces))
    area = np.asarray(comp.area_faces, dtype=float).copy()
    verts: dict[int, np.ndarray] = {k: np.unique(f) for k, f in enumerate(faces)}

    def find(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = int(parent[k])
        return k

    adj = np.asarray(comp.face_adjacency)
    if len(adj):
        edges = np.asarray(comp.face_adjacency_edges)
        length = np.linalg.norm(pts[edges[:, 0]] - pts[edges[:, 1]], axis=1)
        for i in np.argsort(-length, kind="stable"):
            a, b = find(int(adj[i, 0])), find(int(adj[i, 1]))
            if a == b:
                continue
            both = np.union1d(verts[a], verts[b])
            if area[a] + area[b] >= (1.0 - 1e-6) * _hull_area(xy[both]):
                parent[b] = a
                area[a] += area[b]
                verts[a] = both
    roots = np.array([find(k) for k in range(len(faces))])
    return [np.flatnonzero(roots == r) for r in np.unique(roots)]


def split_triangles(tri: np.ndarray, label: np.ndarray, axis: int, value: float
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Split triangles ``(n, 3, 3)`` by the plane ``x[axis] = value``; each output triangle lies
    on one side (a vertex on the plane counts as below). ``label`` (n,) follows each piece.

    A crossing triangle has one vertex ``a`` alone on its side; with ``b``, ``c`` the others
    (in order) and ``p``, ``q`` the plane's points on ``ab`` and ``ac``, it becomes
    ``(a, p, q)``, ``(p, b, c)`` and ``(p, c, q)``: the same orientation, the same area.
    """
    d = tri[:, :, axis] - value
    above = d > 0
    n_above = above.sum(axis=1)
    cross = (n_above == 1) | (n_above == 2)
    if not cross.any():
        return tri, label
    t, dd, up = tri[cross], d[cross], above[cross]
    lone_is_up = n_above[cross] == 1
    lone = np.where(lone_is_up, np.argmax(up, axis=1), np.argmin(up, axis=1))
    rows = np.arange(len(t))
    ia, ib, ic = lone, (lone + 1) % 3, (lone + 2) % 3
    a, b, c = t[rows, ia], t[rows, ib], t[rows, ic]
    da, db, dc = dd[rows, ia], dd[rows, ib], dd[rows, ic]
    p = a + (b - a) * (da / (da - db))[:, None]
    q = a + (c - a) * (da / (da - dc))[:, None]
    parts = np.concatenate([np.stack([a, p, q], 1), np.stack([p, b, c], 1), np.stack([p, c, q], 1)])
    lab = np.tile(label[cross], 3)
    area = np.linalg.norm(np.cross(parts[:, 1] - parts[:, 0], parts[:, 2] - parts[:, 0]), axis=1)
    keep = area > 1e-14
    return (np.concatenate([tri[~cross], parts[keep]]), np.concatenate([label[~cross], lab[keep]]))


def _clip_into_cells(tri: np.ndarray, label: np.ndarray, cell: float, region: np.ndarray | None,
                     thickness: float, stats: PieceStats) -> None:
    area2 = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    tri, label = tri[area2 > 1e-14], label[area2 > 1e-14]  # zero-area triangles hold nothing
    if region is not None:  # cut at the region's border, keep what is inside
        for axis in (0, 1):
            for value in (region[0, axis], region[1, axis]):
                tri, label = split_triangles(tri, label, axis, float(value))
        centre = tri.mean(axis=1)
        inside = np.all((centre[:, :2] >= region[0]) & (centre[:, :2] <= region[1]), axis=1)
        tri, label = tri[inside], label[inside]
    if len(tri) == 0:
        return
    lo, hi = tri.reshape(-1, 3).min(axis=0), tri.reshape(-1, 3).max(axis=0)
    start = np.floor(lo / cell)
    for axis in range(3):
        # only the triangles that reach over a grid plane of this axis are split
        tmin, tmax = tri[:, :, axis].min(axis=1), tri[:, :, axis].max(axis=1)
        over = np.floor(tmax / cell) > np.floor(tmin / cell)
        part, part_label = tri[over], label[over]
        for k in np.arange(start[axis] + 1, np.ceil(hi[axis] / cell)):
            part, part_label = split_triangles(part, part_label, axis, float(k * cell))
        tri, label = np.concatenate([tri[~over], part]), np.concatenate([label[~over], part_label])
    # a face lying on a grid plane goes to the cell behind it (inside a closed solid, whose
    # normals point out), not to a cell of its own; 1 µm is far above the rounding of x / cell
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    ijk = np.floor((tri.mean(axis=1) - 1e-6 * normal) / cell).astype(np.int64)
    key = np.column_stack([label, ijk])
    _, group = np.unique(key, axis=0, return_inverse=True)
    order = np.argsort(group.ravel(), kind="stable")
    bounds = np.flatnonzero(np.diff(group.ravel()[order])) + 1
    for idx in np.split(order, bounds):
        pts = _solid(tri[idx].reshape(-1, 3), thickness, stats)
        if pts is not None:
            stats.pieces.append(pts)
            stats.clipped += 1


def _components(mesh: trimesh.Trimesh) -> Iterable[trimesh.Trimesh]:
    # repair=False: trimesh would otherwise close holes, and an open room (floor and walls, no
    # ceiling) closed by a lid is a convex solid filling the room
    return (c for c in mesh.split(only_watertight=False, repair=False) if len(c.faces))


def convex_pieces(mesh: trimesh.Trimesh, cell: float = 0.3, *, region: np.ndarray | None = None,
                  thickness: float = 0.01) -> PieceStats:
    """Vertex sets whose convex hulls approximate ``mesh`` (see the module docstring).

    Args:
        mesh: any triangle mesh (open, flat, degenerate pieces allowed).
        cell: grid cell [m] for components that are not convex.
        region: ``(2, 2)`` xy min/max [m]; only what reaches into it is kept.
        thickness: [m] given to flat pieces.

    Returns:
        The pieces (``.pieces``) and how many were kept whole, clipped, thickened, skipped.
    """
    stats = PieceStats()
    if region is not None:
        tmin, tmax = mesh.triangles.min(axis=1), mesh.triangles.max(axis=1)
        near = np.all((tmax[:, :2] >= region[0]) & (tmin[:, :2] <= region[1]), axis=1)
        if not near.any():
            return stats
        # whole components that reach into the region (a convex one stays whole)
        label = trimesh.graph.connected_component_labels(mesh.face_adjacency, node_count=len(mesh.faces))
        keep = np.isin(label, np.unique(label[near]))
        cut = mesh.submesh([np.flatnonzero(keep)], append=True)
        assert isinstance(cut, trimesh.Trimesh)  # append=True gives one mesh
        mesh = cut
    rest_tri, rest_label = [], []
    for k, comp in enumerate(_components(mesh)):
        if _principal(np.asarray(comp.vertices))[0][1] < EPS_M:
            stats.skipped += 1  # a point, an edge, a needle: nothing to collide with
            continue
        if _is_convex(comp):
            pts = _solid(np.asarray(comp.vertices), thickness, stats)
            if pts is not None:
                stats.pieces.append(pts)
                stats.whole += 1
            continue
        flat = _principal(np.asarray(comp.vertices))[0][2] < EPS_M
        if flat and len(comp.faces) <= MAX_MERGED_FACES:  # flat: convex polygons, exact
            for idx in flat_convex_parts(comp):
                tri = np.asarray(comp.triangles[idx]).reshape(-1, 3)
                if region is not None and not (np.all(tri[:, :2].max(axis=0) >= region[0])
                                               and np.all(tri[:, :2].min(axis=0) <= region[1])):
                    continue  # a part of a large floor or wall far from the walk
                pts = _solid(tri, thickness, stats)
                if pts is not None:
                    stats.pieces.append(pts)
                    stats.flat_parts += 1
            continue
        rest_tri.append(np.asarray(comp.triangles))
        rest_label.append(np.full(len(comp.faces), k, dtype=np.int64))
    if rest_tri:
        _clip_into_cells(np.concatenate(rest_tri), np.concatenate(rest_label), cell, region,
                         thickness, stats)
    return stats
