"""Which link pairs the self-collision checks test: the allowed-collision matrix, as link pairs.

The matrix itself is computed by :mod:`passo.robot.srdf` (MoveIt Setup Assistant's reasons:
Adjacent, Default, Always, Never). The checkers here only need the set of *disabled* link
pairs. :func:`disabled_link_pairs` accepts that matrix (any object with ``disabled_pairs()``,
``pairs`` or ``is_disabled(a, b)``), a plain iterable of ``(link_a, link_b)`` pairs, or nothing —
then only *adjacent* links are disabled, as MoveIt does: links joined by a joint, where links
without collision geometry are skipped over (a hip-roll link with no geometry makes the pelvis
and the thigh adjacent).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import pinocchio as pin

from passo.errors import InvalidArgument

LinkPair = frozenset[str]


def _pair(a: object, b: object) -> LinkPair:
    return frozenset((str(a), str(b)))


def geometry_links(model: pin.Model, geom_model: pin.GeometryModel) -> list[str]:
    """The link (frame) name of each collision geometry, in geometry order."""
    return [model.frames[g.parentFrame].name for g in geom_model.geometryObjects]


def adjacent_link_pairs(model: pin.Model, geom_model: pin.GeometryModel) -> set[LinkPair]:
    """Link pairs joined by a joint, skipping links without collision geometry.

    Walks pinocchio's frame tree (body frames: the URDF links, fixed joints included) and
    pairs every link with geometry with its nearest ancestor link that has geometry.
    """
    with_geometry = set(geometry_links(model, geom_model))
    body_frames = [f for f in model.frames if f.type == pin.FrameType.BODY]
    # a BODY frame's parent is its joint frame (or the fixed joint frame) whose parent is the
    # parent body: climb until another body with geometry is reached.
    pairs: set[LinkPair] = set()
    for f in body_frames:
        if f.name not in with_geometry:
            continue
        idx = f.parentFrame
        seen = 0
        while seen < len(model.frames):
            seen += 1
            parent = model.frames[idx]
            if parent.type == pin.FrameType.BODY and parent.name != f.name:
                if parent.name in with_geometry:
                    pairs.add(_pair(f.name, parent.name))
                    break
            if idx == parent.parentFrame:  # reached the universe
                break
            idx = parent.parentFrame
    return pairs


def disabled_link_pairs(
    acm: Any, model: pin.Model, geom_model: pin.GeometryModel
) -> set[LinkPair]:
    """The link pairs the self-collision checks skip.

    Args:
        acm: ``None`` (adjacent links only), a self-collision matrix object, or an iterable of
            ``(link_a, link_b)`` pairs.
        model: the robot's kinematic model.
        geom_model: its collision geometry.

    Returns:
        A set of ``frozenset({link_a, link_b})``.

    Raises:
        InvalidArgument: when ``acm`` is none of the accepted kinds or names unknown links.
    """
    if acm is None:
        return adjacent_link_pairs(model, geom_model)
    raw: Iterable[Any]
    if isinstance(getattr(acm, "disabled", None), (dict, set, frozenset, list, tuple)):
        raw = list(acm.disabled)
    elif hasattr(acm, "disabled_pairs") and callable(acm.disabled_pairs):
        raw = acm.disabled_pairs()
    elif hasattr(acm, "pairs"):
        raw = acm.pairs.keys() if isinstance(acm.pairs, dict) else acm.pairs
    elif hasattr(acm, "is_disabled"):
        links = sorted(set(geometry_links(model, geom_model)))
        raw = [(a, b) for i, a in enumerate(links) for b in links[i + 1:] if acm.is_disabled(a, b)]
    elif isinstance(acm, Iterable) and not isinstance(acm, (str, bytes)):
        raw = acm
    else:
        raise InvalidArgument(
            f"acm must be a self-collision matrix or (link_a, link_b) pairs, got {type(acm).__name__}"
        )
    names = {f.name for f in model.frames}
    out: set[LinkPair] = set()
    for item in raw:
        a, b = _endpoints(item)
        for n in (a, b):
            if n not in names:
                raise InvalidArgument(
                    f"allowed-collision matrix names link {n!r}, which the robot does not have"
                )
        out.add(_pair(a, b))
    return out


def robot_acm(robot: Any, acm: Any) -> Any:
    """``acm`` when given, else the robot's own matrix (``robot.self_collision_matrix``, an
    attribute or a method as :class:`passo.robot.Robot` has it), else ``None``."""
    if acm is not None:
        return acm
    own = getattr(robot, "self_collision_matrix", None)
    return own() if callable(own) else own


def _endpoints(item: Any) -> tuple[str, str]:
    """``(a, b)`` of a pair given as a tuple, a frozenset or an object with link1/link2."""
    if hasattr(item, "link1") and hasattr(item, "link2"):
        return str(item.link1), str(item.link2)
    seq = list(item)
    if len(seq) == 1:  # frozenset of one link paired with itself
        return str(seq[0]), str(seq[0])
    if len(seq) < 2:
        raise InvalidArgument(f"a disabled pair needs two link names, got {item!r}")
    return str(seq[0]), str(seq[1])
