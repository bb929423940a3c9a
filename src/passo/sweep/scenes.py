"""Seeded scene generators: where a sweep's robots walk.

Every generator takes a ``numpy.random.Generator`` and its own keyword parameters and returns
a :class:`Scene`: a world (boxes on a floor slab, written as an OBJ mesh beside the scenario,
or an existing world) with a start and a goal stance that are free and joined by a route on the
floor map (:mod:`passo.sweep.floor_route`, a disc of radius ``clearance`` slides from one to
the other). The same seed gives the same scene, to the bit.

* ``clutter`` — boxes strewn on a ``size`` floor until they cover ``density`` of it; start
  and goal ``distance`` apart, kept clear; the boxes are drawn again until a route exists.
* ``corridor`` — a ``length`` × ``width`` corridor cut by ``doors`` partitions, each with a
  doorway whose width is drawn from ``door_widths``, at a random place across the corridor.
* ``rooms`` — an ``nx`` × ``ny`` grid of ``room_size`` rooms, a doorway of ``door_width`` in
  every wall between two rooms, ``boxes_per_room`` boxes in each; start and goal in two
  different rooms.
* ``world`` — any world ``W`` (a built-in name or a file) with a random start and goal
  ``distance`` apart on its free floor.

Both stances face +x (``heading = "fixed"``, the default: a robot that cannot turn its feet
walks any route sideways or backwards), the way to the goal (``"toward"``) or random ways
(``"random"``).
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from passo.errors import ScenarioError
from passo.sweep.floor_route import Box, box_floor_map, pick_pair, route_exists, stance_free
from passo.world.builtin import FLOOR_THICKNESS, WALL_HEIGHT

Pose = tuple[float, float, float]
TRIES = 100
"""Draws of a scene's random parts before a generator gives up (and says which parameter to relax)."""


@dataclass(frozen=True)
class Scene:
    """One generated scene.

    Attributes:
        generator: the generator's name. seed: the seed it was drawn with.
        start, goal: ``(x, y, yaw)`` stances [m, m, rad].
        boxes: obstacles ``(x_min, y_min, z_min, x_max, y_max, z_max)`` [m] standing on the
            floor, or ``None`` for an existing world. floor: ``(x_min, y_min, x_max, y_max)``
            of the floor slab (top at z = 0) [m], or ``None``.
        world: the existing world's source (``world`` generator), else ``None``.
        clearance: the radius [m] of the route guaranteed on the floor map.
        stance_clearance: the radius [m] kept free around the start and the goal (a standing
            robot's two soles and the footstep planner's body clearance need more room than
            its walk through a gap).
        info: what else the generator measured (covered fraction, door widths, …).
    """

    generator: str
    seed: int
    start: Pose
    goal: Pose
    boxes: tuple[Box, ...] | None
    floor: tuple[float, float, float, float] | None
    world: str | None
    clearance: float
    stance_clearance: float
    info: dict[str, Any] = field(default_factory=dict)

    def mesh_boxes(self) -> list[Box]:
        """The floor slab and the obstacles: what the OBJ mesh holds."""
        assert self.floor is not None and self.boxes is not None
        x0, y0, x1, y1 = self.floor
        return [(x0, y0, -FLOOR_THICKNESS, x1, y1, 0.0), *self.boxes]


def _heading(rng: np.random.Generator, heading: str, start: np.ndarray, goal: np.ndarray) -> tuple[Pose, Pose]:
    if heading == "fixed":
        yaw0 = yaw1 = 0.0
    elif heading == "toward":
        yaw0 = yaw1 = math.atan2(goal[1] - start[1], goal[0] - start[0])
    elif heading == "random":
        yaw0, yaw1 = (float(v) for v in rng.uniform(-math.pi, math.pi, 2))
    else:
        raise ScenarioError(f"heading must be 'fixed', 'toward' or 'random', got {heading!r}")
    r = lambda v: round(float(v), 4)  # noqa: E731 - short, and the files stay readable
    return (r(start[0]), r(start[1]), r(yaw0)), (r(goal[0]), r(goal[1]), r(yaw1))


def _rect_distance(b: Box, p: np.ndarray) -> float:
    dx = max(b[0] - p[0], 0.0, p[0] - b[3])
    dy = max(b[1] - p[1], 0.0, p[1] - b[4])
    return math.hypot(dx, dy)


def _box(cx: float, cy: float, sx: float, sy: float, sz: float) -> Box:
    return tuple(round(v, 4) for v in (cx - sx / 2, cy - sy / 2, 0.0, cx + sx / 2, cy + sy / 2, sz))  # type: ignore[return-value]


def clutter(rng: np.random.Generator, *, size: tuple[float, float] = (3.0, 3.0), density: float = 0.1,
            box_size: tuple[float, float] = (0.08, 0.3), box_height: tuple[float, float] = (0.1, 0.4),
            distance: float = 1.5, clearance: float = 0.15, stance_clearance: float = 0.25,
            heading: str = "fixed", inflate: float = 0.05) -> Scene:
    """Random boxes on a floor (module docstring); ``inflate`` [m]: see :func:`box_floor_map`."""
    w, h = (float(v) for v in size)
    if not 0.0 <= density < 0.6:
        raise ScenarioError(f"clutter density is the covered fraction of the floor, 0 to 0.6; got {density}")
    margin = max(clearance, stance_clearance) + inflate + 0.05
    if distance > math.hypot(w, h) - 2 * margin:
        raise ScenarioError(f"clutter distance {distance} m does not fit on a {w} × {h} m floor; "
                            "shorten it or enlarge size")
    floor = (0.0, 0.0, w, h)
    for _ in range(TRIES):
        start = rng.uniform([margin, margin], [w - margin, h - margin])
        a = rng.uniform(-math.pi, math.pi)
        goal = start + distance * np.array([math.cos(a), math.sin(a)])
        if not (margin <= goal[0] <= w - margin and margin <= goal[1] <= h - margin):
            continue
        boxes: list[Box] = []
        area, target = 0.0, density * w * h
        for _draw in range(20 * TRIES):
            if area >= target:
                break
            sx, sy = rng.uniform(*box_size, 2)
            sz = rng.uniform(*box_height)
            cx, cy = rng.uniform([0.0, 0.0], [w, h])
            b = _box(float(cx), float(cy), float(sx), float(sy), float(sz))
            if min(_rect_distance(b, start), _rect_distance(b, goal)) < stance_clearance + inflate:
                continue
            boxes.append(b)
            area += float(sx * sy)
        fm = box_floor_map(boxes, floor, inflate=inflate)
        if route_exists(fm, start, goal, clearance):
            s, g = _heading(rng, heading, start, goal)
            return Scene("clutter", 0, s, g, tuple(boxes), floor, None, clearance, stance_clearance,
                         {"covered": round(area / (w * h), 4), "boxes": len(boxes)})
    raise ScenarioError(f"clutter: no scene with a route in {TRIES} draws; lower density ({density}) "
                        f"or clearance ({clearance})")


def corridor(rng: np.random.Generator, *, length: float = 4.0, width: float = 0.8, doors: int = 2,
             door_widths: tuple[float, ...] = (0.45, 0.6), wall: float = 0.1, clearance: float = 0.15,
             stance_clearance: float = 0.2, heading: str = "fixed", inflate: float = 0.05) -> Scene:
    """A corridor cut by partitions with doorways (module docstring); the partitions stand
    between the ends' stance clearances, one per equal slot, at a random place in its middle half."""
    if not door_widths or min(door_widths) <= 0 or max(door_widths) > width:
        raise ScenarioError(f"corridor door_widths must be > 0 and at most the width {width} m; got {door_widths}")
    boxes: list[Box] = [(-wall, -wall, 0.0, length + wall, 0.0, WALL_HEIGHT),
                        (-wall, width, 0.0, length + wall, width + wall, WALL_HEIGHT),
                        (-wall, 0.0, 0.0, 0.0, width, WALL_HEIGHT),
                        (length, 0.0, 0.0, length + wall, width, WALL_HEIGHT)]
    floor = (-wall, -wall, length + wall, width + wall)
    widths = []
    end = max(clearance, stance_clearance) + inflate + 0.05
    x_lo = end + stance_clearance + inflate + wall / 2
    if doors and length - 2 * x_lo < -1e-9:
        raise ScenarioError(f"corridor: {length} m is too short for partitions clear of the stances; "
                            f"make it at least {2 * x_lo:.2f} m or lower stance_clearance")
    slot = (length - 2 * x_lo) / max(doors, 1)
    for k in range(doors):
        x = x_lo + slot * (k + 0.5 + rng.uniform(-0.25, 0.25))
        dw = float(door_widths[int(rng.integers(len(door_widths)))])
        y0 = float(rng.uniform(0.0, width - dw))
        widths.append(dw)
        x0, x1 = round(x - wall / 2, 4), round(x + wall / 2, 4)
        if y0 > 1e-6:
            boxes.append((x0, 0.0, 0.0, x1, round(y0, 4), WALL_HEIGHT))
        if y0 + dw < width - 1e-6:
            boxes.append((x0, round(y0 + dw, 4), 0.0, x1, width, WALL_HEIGHT))
    start, goal = np.array([end, width / 2]), np.array([length - end, width / 2])
    fm = box_floor_map(boxes, floor, inflate=inflate)
    if not (stance_free(fm, start, stance_clearance) and stance_free(fm, goal, stance_clearance)):
        raise ScenarioError(f"corridor: a {width} m corridor leaves no {stance_clearance} m stance_clearance at "
                            "its ends (beside the voxels' inflate); widen it or lower stance_clearance")
    if not route_exists(fm, start, goal, clearance):
        raise ScenarioError(f"corridor: a doorway of {min(widths)} m has no route {clearance} m wide "
                            f"(its voxels take {inflate} m on each side); widen door_widths or lower clearance")
    s, g = _heading(rng, heading, start, goal)
    return Scene("corridor", 0, s, g, tuple(boxes), floor, None, clearance, stance_clearance,
                 {"door_widths": widths})


def rooms(rng: np.random.Generator, *, nx: int = 2, ny: int = 2, room_size: float = 1.5,
          door_width: float = 0.5, boxes_per_room: int = 1, box_size: tuple[float, float] = (0.1, 0.3),
          wall: float = 0.1, clearance: float = 0.15, stance_clearance: float = 0.25, heading: str = "fixed",
          inflate: float = 0.05) -> Scene:
    """A grid of rooms joined by doorways (module docstring)."""
    if nx * ny < 2 or not 0 < door_width < room_size:
        raise ScenarioError("rooms needs at least two rooms (nx × ny ≥ 2) and 0 < door_width < room_size")
    L = room_size
    W, H = nx * L, ny * L
    boxes: list[Box] = [(-wall, -wall, 0.0, W + wall, 0.0, WALL_HEIGHT), (-wall, H, 0.0, W + wall, H + wall, WALL_HEIGHT),
                        (-wall, 0.0, 0.0, 0.0, H, WALL_HEIGHT), (W, 0.0, 0.0, W + wall, H, WALL_HEIGHT)]
    t = wall / 2
    for i in range(1, nx):  # walls x = i L between rooms, one doorway per room they separate
        for j in range(ny):
            d0 = j * L + float(rng.uniform(wall, L - wall - door_width))
            boxes += [(i * L - t, j * L, 0.0, i * L + t, d0, WALL_HEIGHT),
                      (i * L - t, d0 + door_width, 0.0, i * L + t, (j + 1) * L, WALL_HEIGHT)]
    for j in range(1, ny):
        for i in range(nx):
            d0 = i * L + float(rng.uniform(wall, L - wall - door_width))
            boxes += [(i * L, j * L - t, 0.0, d0, j * L + t, WALL_HEIGHT),
                      (d0 + door_width, j * L - t, 0.0, (i + 1) * L, j * L + t, WALL_HEIGHT)]
    boxes = [tuple(round(v, 4) for v in b) for b in boxes]  # type: ignore[misc]
    floor = (-wall, -wall, W + wall, H + wall)
    walls = list(boxes)
    m = max(clearance, stance_clearance) + inflate + wall
    for _ in range(TRIES):
        a, b = rng.choice(nx * ny, size=2, replace=False)
        pts = [np.array([(r % nx) * L, (r // nx) * L]) + rng.uniform(m, L - m, 2) for r in (a, b)]
        clutter_boxes = []
        for r in range(nx * ny):
            for _k in range(boxes_per_room):
                sx, sy = rng.uniform(*box_size, 2)
                c = np.array([(r % nx) * L, (r // nx) * L]) + rng.uniform(m, L - m, 2)
                bx = _box(float(c[0]), float(c[1]), float(sx), float(sy), float(rng.uniform(0.1, 0.4)))
                if min(_rect_distance(bx, p) for p in pts) >= stance_clearance + inflate:
                    clutter_boxes.append(bx)
        boxes = walls + clutter_boxes
        if route_exists(box_floor_map(boxes, floor, inflate=inflate), pts[0], pts[1], clearance):
            s, g = _heading(rng, heading, pts[0], pts[1])
            return Scene("rooms", 0, s, g, tuple(boxes), floor, None, clearance, stance_clearance,
                         {"rooms": [int(a), int(b)]})
    raise ScenarioError(f"rooms: no scene with a route in {TRIES} draws; widen door_width ({door_width}) "
                        f"or lower clearance ({clearance})")


_FLOOR_MAPS: dict[tuple[Any, ...], Any] = {}


def world(rng: np.random.Generator, *, source: str = "room", distance: float = 1.5, clearance: float = 0.15,
          stance_clearance: float = 0.25, height: float = 0.5, floor_resolution: float = 0.02, tolerance: float = 0.1,
          heading: str = "fixed") -> Scene:
    """Random start and goal on an existing world's free floor (module docstring).

    ``height`` [m]: the band above the floor whose obstacles block it (a robot's height);
    the world's floor map is built once per process.
    """
    key = (source, height, floor_resolution)
    if key not in _FLOOR_MAPS:
        from passo.world import load_world

        w = load_world(source)
        z0 = float(w.floor_z)
        _FLOOR_MAPS[key] = w.floor_map(resolution=floor_resolution, z_band=(z0, z0 + height))
    pair = pick_pair(_FLOOR_MAPS[key], rng, distance=distance, clearance=clearance, tolerance=tolerance,
                     tries=TRIES, stance_clearance=stance_clearance)
    if pair is None:
        raise ScenarioError(f"world {source}: no start and goal {distance} m apart with {stance_clearance} m "
                            "stance_clearance on its floor; shorten distance or lower stance_clearance")
    s, g = _heading(rng, heading, *pair)
    return Scene("world", 0, s, g, None, None, source, clearance, stance_clearance, {})


GENERATORS: dict[str, Callable[..., Scene]] = {"clutter": clutter, "corridor": corridor, "rooms": rooms,
                                               "world": world}


def generator_keys(name: str) -> list[str]:
    """The parameters generator ``name`` takes."""
    return [p for p in inspect.signature(GENERATORS[name]).parameters if p != "rng"]


def generate(name: str, seed: int, params: Mapping[str, Any] | None = None) -> Scene:
    """The scene of generator ``name`` with ``params`` for ``seed`` (same seed, same scene).

    Raises:
        ScenarioError: an unknown generator or parameter, or parameters that admit no scene.
    """
    from dataclasses import replace

    if name not in GENERATORS:
        raise ScenarioError(f"unknown scene generator {name!r}; the generators: {', '.join(GENERATORS)}")
    params = dict(params or {})
    unknown = sorted(set(params) - set(generator_keys(name)))
    if unknown:
        raise ScenarioError(f"scene generator {name!r} has no parameter {', '.join(unknown)}; "
                            f"its parameters: {', '.join(generator_keys(name))}")
    for k, v in params.items():
        if isinstance(v, list):
            params[k] = tuple(v)
    try:
        scene = GENERATORS[name](np.random.default_rng(seed), **params)
    except TypeError as e:
        raise ScenarioError(f"scene generator {name!r}: {e}") from e
    return replace(scene, seed=int(seed))
