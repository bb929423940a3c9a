"""Standard ROS 2 messages of a walk, built with rosbags' typestore (no ROS installed).

Every builder returns rosbags message objects of ROS 2 Humble's definitions (identical to
Jazzy's for these types): ``sensor_msgs/JointState``, ``tf2_msgs/TFMessage``, ``std_msgs/String``,
``visualization_msgs/MarkerArray``, ``nav_msgs/Path``, ``geometry_msgs/PointStamped`` and
``PolygonStamped``, ``trajectory_msgs/JointTrajectory``. Frames: ``world`` is the world frame
(z up); the floating base is ``world → <the URDF's root link>``. Times are the plan's [s] as
``builtin_interfaces/Time`` (the walk starts at t = 0).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from rosbags.typesys import Stores, get_typestore

from passo.balance.support import sole_polygon_from_pose

TYPESTORE = get_typestore(Stores.ROS2_HUMBLE)
WORLD_FRAME = "world"
#: Footstep colours, as the viewer draws them (RGB 0–255).
LEFT_RGB = (40, 110, 230)
RIGHT_RGB = (230, 60, 50)

_T = TYPESTORE.types
Time = _T["builtin_interfaces/msg/Time"]
Duration = _T["builtin_interfaces/msg/Duration"]
Header = _T["std_msgs/msg/Header"]
String = _T["std_msgs/msg/String"]
ColorRGBA = _T["std_msgs/msg/ColorRGBA"]
Point = _T["geometry_msgs/msg/Point"]
Point32 = _T["geometry_msgs/msg/Point32"]
Quaternion = _T["geometry_msgs/msg/Quaternion"]
Vector3 = _T["geometry_msgs/msg/Vector3"]
Pose = _T["geometry_msgs/msg/Pose"]
PoseStamped = _T["geometry_msgs/msg/PoseStamped"]
PointStamped = _T["geometry_msgs/msg/PointStamped"]
Polygon = _T["geometry_msgs/msg/Polygon"]
PolygonStamped = _T["geometry_msgs/msg/PolygonStamped"]
Transform = _T["geometry_msgs/msg/Transform"]
TransformStamped = _T["geometry_msgs/msg/TransformStamped"]
TFMessage = _T["tf2_msgs/msg/TFMessage"]
JointState = _T["sensor_msgs/msg/JointState"]
CompressedImage = _T["sensor_msgs/msg/CompressedImage"]
Marker = _T["visualization_msgs/msg/Marker"]
MarkerArray = _T["visualization_msgs/msg/MarkerArray"]
MeshFile = _T["visualization_msgs/msg/MeshFile"]
PathMsg = _T["nav_msgs/msg/Path"]
JointTrajectory = _T["trajectory_msgs/msg/JointTrajectory"]
JointTrajectoryPoint = _T["trajectory_msgs/msg/JointTrajectoryPoint"]

_EMPTY = np.zeros(0, dtype=np.float64)
_LINE_STRIP, _ADD = 4, 0  # visualization_msgs/Marker constants


def nanoseconds(t: float) -> int:
    """Time [s] as integer nanoseconds (the bag's log time)."""
    return round(float(t) * 1e9)


def stamp(t: float) -> Any:
    """``builtin_interfaces/Time`` of ``t`` [s] ≥ 0."""
    sec, nsec = divmod(nanoseconds(t), 1_000_000_000)
    return Time(sec=int(sec), nanosec=int(nsec))


def duration(t: float) -> Any:
    sec, nsec = divmod(nanoseconds(t), 1_000_000_000)
    return Duration(sec=int(sec), nanosec=int(nsec))


def header(t: float, frame: str = WORLD_FRAME) -> Any:
    return Header(stamp=stamp(t), frame_id=frame)


def yaw_quaternion(yaw: float) -> Any:
    return Quaternion(x=0.0, y=0.0, z=float(np.sin(yaw / 2)), w=float(np.cos(yaw / 2)))


def joint_state(t: float, names: Sequence[str], q: NDArray[np.float64], qd: NDArray[np.float64] | None = None) -> Any:
    """``sensor_msgs/JointState`` of positions ``q`` (and velocities ``qd``) at ``t``."""
    return JointState(header=header(t, ""), name=list(names), position=np.asarray(q, dtype=np.float64),
                      velocity=_EMPTY if qd is None else np.asarray(qd, dtype=np.float64), effort=_EMPTY)


def transform(t: float, parent: str, child: str, xyz: Sequence[float], qxyzw: Sequence[float]) -> Any:
    """``geometry_msgs/TransformStamped`` ``parent → child``; quaternion ``(x, y, z, w)``."""
    return TransformStamped(
        header=header(t, parent), child_frame_id=child,
        transform=Transform(translation=Vector3(x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2])),
                            rotation=Quaternion(x=float(qxyzw[0]), y=float(qxyzw[1]), z=float(qxyzw[2]),
                                                w=float(qxyzw[3]))))


def tf_message(transforms: Sequence[Any]) -> Any:
    return TFMessage(transforms=list(transforms))


def string(text: str) -> Any:
    return String(data=text)


def point_stamped(t: float, xyz: Sequence[float]) -> Any:
    return PointStamped(header=header(t), point=Point(x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2])))


def polygon_stamped(t: float, pts: NDArray[np.float64]) -> Any:
    """``geometry_msgs/PolygonStamped`` of ``(n, 3)`` world points."""
    return PolygonStamped(header=header(t), polygon=Polygon(
        points=[Point32(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in pts]))


def sole_outline(step: dict[str, Any], sole: NDArray[np.float64]) -> NDArray[np.float64]:
    """The sole polygon around a footstep's sole centre, in the world, as ``(n, 3)`` at its z."""
    xy = sole_polygon_from_pose(sole.tolist(), (step["x"], step["y"], step["yaw"]))
    return np.column_stack([xy, np.full(len(xy), float(step.get("z", 0.0)))])


def _color(rgb: Sequence[int], alpha: float = 1.0) -> Any:
    return ColorRGBA(r=rgb[0] / 255, g=rgb[1] / 255, b=rgb[2] / 255, a=float(alpha))


def footstep_markers(t: float, steps: Sequence[dict[str, Any]], soles: dict[str, NDArray[np.float64]]) -> Any:
    """``visualization_msgs/MarkerArray``: each footstep's sole outline as a closed ``LINE_STRIP``
    (left blue, right red, as the viewer), ``ns="footsteps"``, ``id`` the step's index."""
    markers = []
    for i, st in enumerate(steps):
        pts = sole_outline(st, soles[st["side"]])
        pts = np.vstack([pts, pts[:1]])
        markers.append(Marker(
            header=header(t), ns="footsteps", id=i, type=_LINE_STRIP, action=_ADD,
            pose=Pose(position=Point(x=0.0, y=0.0, z=0.0), orientation=Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)),
            scale=Vector3(x=0.004, y=0.0, z=0.0),
            color=_color(LEFT_RGB if st["side"] == "left" else RIGHT_RGB),
            lifetime=duration(0.0), frame_locked=False,
            points=[Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in pts], colors=[],
            texture_resource="", texture=CompressedImage(header=header(0.0, ""), format="", data=np.zeros(0, np.uint8)),
            uv_coordinates=[], text=st["side"], mesh_resource="",
            mesh_file=MeshFile(filename="", data=np.zeros(0, np.uint8)), mesh_use_embedded_materials=False))
    return MarkerArray(markers=markers)


def footstep_path(t: float, steps: Sequence[dict[str, Any]]) -> Any:
    """``nav_msgs/Path`` of the sole centres, in plan order, each with its yaw."""
    return PathMsg(header=header(t), poses=[
        PoseStamped(header=header(t), pose=Pose(
            position=Point(x=float(s["x"]), y=float(s["y"]), z=float(s.get("z", 0.0))),
            orientation=yaw_quaternion(float(s["yaw"])))) for s in steps])


def joint_trajectory(t: float, names: Sequence[str], times: NDArray[np.float64],
                     q: NDArray[np.float64], qd: NDArray[np.float64] | None = None, frame: str = WORLD_FRAME) -> Any:
    """``trajectory_msgs/JointTrajectory``: one point per row of ``q``, ``time_from_start`` = ``times``."""
    pts = [JointTrajectoryPoint(positions=np.asarray(q[i], dtype=np.float64),
                                velocities=_EMPTY if qd is None else np.asarray(qd[i], dtype=np.float64),
                                accelerations=_EMPTY, effort=_EMPTY, time_from_start=duration(times[i]))
           for i in range(len(q))]
    return JointTrajectory(header=header(t, frame), joint_names=list(names), points=pts)
