"""A walk directory (or a ``path.json``) as a ROS 2 bag in MCAP storage, written without ROS.

The writer is rosbags' (``rosbags.rosbag2.Writer`` with its MCAP storage and its ROS 2 Humble
typestore): one pure-Python dependency that serializes CDR, writes the ``ros2msg`` schemas
Foxglove and ``ros2 bag`` read, the QoS profiles of each topic (``/robot_description``
transient-local, as a latched topic) and ``metadata.yaml``, and reads bags back for the tests.
``mcap`` + ``mcap-ros2-support`` would need every message definition text and the
``metadata.yaml`` written by hand. The MCAP chunks are zstd-compressed (as rosbag2's MCAP
plugin writes them; every MCAP reader decompresses them).

``OUT`` ending in ``.mcap`` is that single MCAP file (Foxglove, ``mcap`` and rosbags open it,
and recent ``ros2 bag`` releases); any other ``OUT`` is a ROS 2 bag folder ``OUT/`` holding
``metadata.yaml`` and ``OUT.mcap`` (what ``ros2 bag info|play OUT`` reads). Either is written
under a temporary name and renamed into place once complete: a failure leaves nothing.

Topics of a walk directory (times: the plan's, from t = 0 s; frames ``world`` and the URDF's):

=========================  ====================================  ==============================
``/robot_description``     ``std_msgs/String``                   the URDF, once, transient-local
``/tf_static``             ``tf2_msgs/TFMessage``                the URDF's fixed joints, once
``/joint_states``          ``sensor_msgs/JointState``            every control tick
``/tf``                    ``tf2_msgs/TFMessage``                ``world → root link``, every tick
                                                                 (``link_tf``: every joint too)
``/footsteps``             ``visualization_msgs/MarkerArray``    sole outlines, once
``/footsteps/path``        ``nav_msgs/Path``                     sole centres, once
``/com``, ``/zmp``         ``geometry_msgs/PointStamped``        every row of ``com_zmp.csv``
``/support_polygon``       ``geometry_msgs/PolygonStamped``      at the start of every phase
``/sim/joint_states``,     as above                              the simulated run, when present
``/sim/tf``
``/limb_path``             ``trajectory_msgs/JointTrajectory``   ``path.json``, when present
=========================  ====================================  ==============================
"""

from __future__ import annotations

import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from passo.balance.support import support_polygon
from passo.errors import FileMissing, InputError, OutputError, PassoError
from passo.export import ros2_messages as m
from passo.trajectory import JointTrajectory

LATCHED = ("/robot_description", "/tf_static", "/footsteps", "/footsteps/path", "/limb_path")


@dataclass
class Topic:
    """One topic of the bag: its name, type and ``(time [s], message)`` list."""

    name: str
    msgtype: str
    messages: list[tuple[float, Any]] = field(default_factory=list)


def _urdf_frames(text: str, where: str) -> tuple[str, list[tuple[str, str, list[float], list[float]]]]:
    """The root link and the fixed joints ``(parent, child, xyz, quaternion xyzw)`` of a URDF."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as e:
        raise InputError(f"{where} is not a readable URDF ({e}); regenerate the walk directory") from e
    links = [el.get("name", "") for el in root.findall("link")]
    children = {c.get("link", "") for c in root.findall("joint/child")}
    roots = [n for n in links if n not in children]
    if not roots:
        raise InputError(f"{where}: the URDF has no root link")
    fixed = []
    for j in root.findall("joint"):
        if j.get("type") != "fixed" or j.find("parent") is None or j.find("child") is None:
            continue
        o = j.find("origin")
        xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
        rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
        q = Rotation.from_euler("xyz", rpy).as_quat().tolist()  # extrinsic x, y, z: Rz·Ry·Rx
        fixed.append((j.find("parent").get("link", ""), j.find("child").get("link", ""), xyz, q))  # type: ignore[union-attr]
    return roots[0], fixed


def _floats(text: str | None, default: str) -> NDArray[np.float64]:
    return np.array([float(v) for v in (text or default).split()], dtype=float)


def joint_transforms(urdf: str, traj: JointTrajectory) -> list[tuple[str, str, NDArray[np.float64], NDArray[np.float64]]]:
    """``(parent, child, xyz (N, 3), quaternion xyzw (N, 4))`` of every moving joint of a URDF at
    each row of ``traj``: what robot_state_publisher puts on ``/tf``.

    ``T_parent_child = T_origin · motion(q)``: a rotation of ``q`` about the joint axis
    (revolute, continuous) or a translation of ``q`` along it (prismatic); mimic joints follow
    their joint (``multiplier · q + offset``); a joint without a column stands at 0.
    """
    root = ET.fromstring(urdf)
    col = {n: i for i, n in enumerate(traj.joint_names)}
    els = {j.get("name", ""): j for j in root.findall("joint")}
    n = len(traj.time)

    def q_of(name: str, depth: int = 0) -> NDArray[np.float64]:
        if name in col:
            return np.asarray(traj.positions[:, col[name]], dtype=float)
        mimic = els[name].find("mimic") if name in els else None
        if mimic is not None and mimic.get("joint") in els and depth < 8:
            return (float(mimic.get("multiplier", "1")) * q_of(mimic.get("joint", ""), depth + 1)
                    + float(mimic.get("offset", "0")))
        return np.zeros(n)

    out = []
    for name, j in els.items():
        kind = j.get("type")
        if kind not in ("revolute", "continuous", "prismatic") or j.find("parent") is None or j.find("child") is None:
            continue
        o = j.find("origin")
        xyz = _floats(o.get("xyz") if o is not None else None, "0 0 0")
        R0 = Rotation.from_euler("xyz", _floats(o.get("rpy") if o is not None else None, "0 0 0"))
        ax_el = j.find("axis")
        axis = _floats(ax_el.get("xyz") if ax_el is not None else None, "1 0 0")
        axis = axis / max(float(np.linalg.norm(axis)), 1e-12)
        q = q_of(name)
        if kind == "prismatic":
            quat = np.tile(R0.as_quat(), (n, 1))
            t = xyz + R0.apply(np.outer(q, axis))
        else:
            quat = (R0 * Rotation.from_rotvec(np.outer(q, axis))).as_quat()
            t = np.tile(xyz, (n, 1))
        out.append((j.find("parent").get("link", ""), j.find("child").get("link", ""), t, quat))  # type: ignore[union-attr]
    return out


def _trajectory_topics(traj: JointTrajectory, root: str, prefix: str, urdf: str | None = None) -> list[Topic]:
    t = np.asarray(traj.time, dtype=float)
    qd = np.gradient(traj.positions, t, axis=0) if len(t) > 1 else np.zeros_like(traj.positions)
    js, tf = Topic(f"{prefix}/joint_states", "sensor_msgs/msg/JointState"), Topic(f"{prefix}/tf", "tf2_msgs/msg/TFMessage")
    links = joint_transforms(urdf, traj) if urdf is not None else []
    for i, ti in enumerate(t):
        js.messages.append((ti, m.joint_state(ti, traj.joint_names, traj.positions[i], qd[i])))
        b = traj.base[i]
        tfs = [m.transform(ti, m.WORLD_FRAME, root, b[:3], b[3:7])]
        tfs += [m.transform(ti, p, c, xyz[i], q[i]) for p, c, xyz, q in links]
        tf.messages.append((ti, m.tf_message(tfs)))
    return [js, tf]


def _support_feet(phase: dict[str, Any], steps: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The footsteps under the feet of a phase: per supporting side, its latest step up to the
    phase's step (the start stance is steps 0 and 1)."""
    last = max(int(phase.get("step", -1)), 1)
    out = []
    for side in phase.get("support", []):
        idx = [i for i in range(min(last, len(steps) - 1) + 1) if steps[i]["side"] == side]
        if idx:
            out.append(steps[idx[-1]])
    return out


def walk_topics(directory: str | os.PathLike[str], *, link_tf: bool = False) -> list[Topic]:
    """Every topic of a walk directory (see the module docstring).

    Args:
        directory: The walk directory.
        link_tf: Also put every moving joint's transform on ``/tf`` (and ``/sim/tf``), as
            robot_state_publisher would: for viewers that place the links from ``/tf`` alone
            (Foxglove without ROS). Off by default: with ``ros2 bag play``, robot_state_publisher
            publishes them.

    Raises:
        PassoError: A missing or broken walk directory (no summary.json, trajectory.csv,
            footsteps.json, or an unreadable URDF), each saying what to regenerate.
    """
    from passo.viewer.walk_data import WalkData

    d = Path(directory)
    data = WalkData.load(d)
    if data.trajectory is None or data.footsteps is None:
        missing = [f for f, v in (("trajectory.csv", data.trajectory), ("footsteps.json", data.footsteps)) if v is None]
        raise InputError(f"{d} holds no {' or '.join(missing)}; export a walk directory written by passo walk "
                         "or passo demo")
    urdf_path = data.robot_urdf
    if not urdf_path or not Path(urdf_path).is_file():
        raise FileMissing(urdf_path or "(none named)", f"robot URDF of {d / 'summary.json'} (robot_urdf)")
    urdf = Path(urdf_path).read_text()
    root, fixed = _urdf_frames(urdf, urdf_path)
    steps = data.footsteps["footsteps"]
    feet = data.summary.get("feet") or data.footsteps.get("feet") or {}
    try:
        soles = {s: np.asarray(feet[s]["sole"], dtype=float).reshape(-1, 2) for s in ("left", "right")}
    except (KeyError, TypeError, ValueError) as e:
        raise InputError(f"{d}: summary.json has no sole polygons (feet.left/right.sole); regenerate the walk") from e
    topics = [Topic("/robot_description", "std_msgs/msg/String", [(0.0, m.string(urdf))]),
              Topic("/tf_static", "tf2_msgs/msg/TFMessage",
                    [(0.0, m.tf_message([m.transform(0.0, p, c, xyz, q) for p, c, xyz, q in fixed]))])]
    topics += _trajectory_topics(data.trajectory, root, "", urdf if link_tf else None)
    topics.append(Topic("/footsteps", "visualization_msgs/msg/MarkerArray", [(0.0, m.footstep_markers(0.0, steps, soles))]))
    topics.append(Topic("/footsteps/path", "nav_msgs/msg/Path", [(0.0, m.footstep_path(0.0, steps))]))
    phases = [p for p in data.summary.get("phases", []) if isinstance(p, dict) and "t0" in p]
    poly = Topic("/support_polygon", "geometry_msgs/msg/PolygonStamped")
    z_of_phase = []
    for ph in phases:
        under = _support_feet(ph, steps)
        z = float(np.mean([s.get("z", 0.0) for s in under])) if under else 0.0
        z_of_phase.append(z)
        if under:
            hull = support_polygon([m.sole_outline(s, soles[s["side"]])[:, :2] for s in under])
            poly.messages.append((float(ph["t0"]), m.polygon_stamped(float(ph["t0"]), np.column_stack(
                [hull, np.full(len(hull), z)]))))
    if data.com_zmp is not None:
        com, zmp = Topic("/com", "geometry_msgs/msg/PointStamped"), Topic("/zmp", "geometry_msgs/msg/PointStamped")
        t0s = np.array([float(p["t0"]) for p in phases]) if phases else np.zeros(0)
        for row in data.com_zmp:
            k = int(np.searchsorted(t0s, row[0], side="right")) - 1
            z = z_of_phase[k] if 0 <= k < len(z_of_phase) else float(steps[0].get("z", 0.0))
            com.messages.append((float(row[0]), m.point_stamped(row[0], row[1:4])))
            zmp.messages.append((float(row[0]), m.point_stamped(row[0], (row[4], row[5], z))))
        topics += [com, zmp]
    if poly.messages:
        topics.append(poly)
    if data.sim_trajectory is not None:
        topics += _trajectory_topics(data.sim_trajectory, root, "/sim", urdf if link_tf else None)
    if (d / "path.json").is_file():
        topics.append(limb_path_topic(d / "path.json"))
    return topics


def limb_path_topic(path: str | os.PathLike[str]) -> Topic:
    """``/limb_path``: the planned limb path of a ``path.json`` as one JointTrajectory.

    ``path.json`` names no robot, so its waypoints are timed rest to rest at 1 rad/s and
    2 rad/s² on every joint (:func:`passo.planning.path.time_parameterize.segment_profiles`).
    """
    traj = limb_path_trajectory(path)
    names, times, q = traj
    return Topic("/limb_path", "trajectory_msgs/msg/JointTrajectory", [(0.0, m.joint_trajectory(0.0, names, times, q))])


def limb_path_trajectory(path: str | os.PathLike[str]) -> tuple[list[str], np.ndarray, np.ndarray]:
    """``(joint names, waypoint times [s], positions)`` of a ``path.json``."""
    import json

    from passo.planning.path.time_parameterize import segment_profiles

    p = Path(path)
    try:
        doc = json.loads(p.read_text())
        names = [str(n) for n in doc["joint_names"]]
        q = np.asarray(doc["path"], dtype=float).reshape(-1, len(names))
    except FileNotFoundError as e:
        raise FileMissing(p, "path.json") from e
    except (ValueError, KeyError, TypeError) as e:
        raise InputError(f"{p} is not a path.json of passo motion (joint_names, path): {e}") from e
    if len(q) == 0:
        raise InputError(f"{p} holds an empty path (status {doc.get('status')!r}); plan a motion that succeeded")
    T, _, _ = segment_profiles(np.diff(q, axis=0), np.ones(len(names)), 2.0 * np.ones(len(names)))
    return names, np.concatenate([[0.0], np.cumsum(T)]), q


def path_json_topics(path: str | os.PathLike[str]) -> list[Topic]:
    """The topics of a ``path.json`` alone: ``/limb_path`` and ``/joint_states`` at its waypoints."""
    names, times, q = limb_path_trajectory(path)
    js = Topic("/joint_states", "sensor_msgs/msg/JointState",
               [(float(t), m.joint_state(float(t), names, q[i])) for i, t in enumerate(times)])
    return [limb_path_topic(path), js]


def _qos(latched: bool) -> Any:
    from rosbags.interfaces import (
        Qos,
        QosDurability,
        QosHistory,
        QosLiveliness,
        QosReliability,
        QosTime,
    )

    inf = QosTime(9223372036, 854775807)
    return Qos(QosHistory.KEEP_LAST, 1 if latched else 10, QosReliability.RELIABLE,
               QosDurability.TRANSIENT_LOCAL if latched else QosDurability.VOLATILE, inf, inf,
               QosLiveliness.AUTOMATIC, inf, False)


def write_bag(topics: list[Topic], out: str | os.PathLike[str]) -> Path:
    """Write ``topics`` as a ROS 2 MCAP bag: the file ``OUT.mcap``, or the bag folder ``OUT/``.

    Raises:
        OutputError: The folder to write in does not exist, or ``OUT`` is in the way.
    """
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.rosbag2.enums import CompressionFormat, CompressionMode

    final = Path(out)
    as_file = final.suffix.lower() == ".mcap"
    parent = final.parent if str(final.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"output directory does not exist: {parent}; create it first")
    if final.exists() and as_file == final.is_dir():
        raise OutputError(f"{final} exists and is a {'folder' if as_file else 'file'}; choose another output path")
    from passo._io import atomic_dir, atomic_path

    staging = atomic_path(final) if as_file else atomic_dir(final, overwrite=True)
    work = Path(tempfile.mkdtemp(prefix=f".{final.name}.", suffix=".part", dir=parent))
    try:
        with staging as staged:  # published with the command's other outputs (passo._io)
            bag = work / (final.stem if as_file else final.name)
            w = Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP)
            w.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)  # MCAP's zstd chunks
            with w:
                events = []
                for k, tp in enumerate(topics):
                    conn = w.add_connection(tp.name, tp.msgtype, typestore=m.TYPESTORE,
                                            offered_qos_profiles=[_qos(tp.name in LATCHED)])
                    events += [(m.nanoseconds(t), k, i, conn) for i, (t, _) in enumerate(tp.messages)]
                events.sort(key=lambda e: (e[0], e[1], e[2]))
                for ns, k, i, conn in events:
                    msg = topics[k].messages[i][1]
                    w.write(conn, ns, m.TYPESTORE.serialize_cdr(msg, topics[k].msgtype))
            if as_file:
                os.replace(bag / f"{bag.name}.mcap", staged)
            else:
                for f in bag.iterdir():
                    os.replace(f, staged / f.name)
    except PassoError:
        raise
    except OSError as e:
        raise OutputError(f"cannot write {final}: {e}") from e
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return final
