"""``passo export``: a walk directory as a ROS 2 MCAP bag, read back with rosbags and with mcap."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from passo.cli import main
from passo.progress import set_quiet

set_quiet(True)

TOPICS = {
    "/robot_description": "std_msgs/msg/String",
    "/tf_static": "tf2_msgs/msg/TFMessage",
    "/joint_states": "sensor_msgs/msg/JointState",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/footsteps": "visualization_msgs/msg/MarkerArray",
    "/footsteps/path": "nav_msgs/msg/Path",
    "/com": "geometry_msgs/msg/PointStamped",
    "/zmp": "geometry_msgs/msg/PointStamped",
    "/support_polygon": "geometry_msgs/msg/PolygonStamped",
    "/sim/joint_states": "sensor_msgs/msg/JointState",
    "/sim/tf": "tf2_msgs/msg/TFMessage",
}


@pytest.fixture(scope="module")
def walk_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """One short simulated walk of passo-mini on the empty floor (as tests/test_pipeline.py's),
    through ``passo walk SCENARIO --mcap OUT``: the walk directory and the bag written with it."""
    d = tmp_path_factory.mktemp("walks")
    (d / "s.toml").write_text('start = [-0.25, 0.0, 0.0]\ngoal = [0.1, 0.05, 0.4]\n[world]\nsource = "empty"\n'
                              '[robot]\nsource = "passo-mini"\n[footsteps]\ntime_limit = 3.0\n'
                              'until_first_solution = true\n[walking]\ngenerator = "preview"\n[simulation]\n')
    assert main(["walk", str(d / "s.toml"), "-o", str(d / "walk"), "--mcap", str(d / "walk.mcap")]) in (0, 1)
    return d / "walk", d / "walk.mcap"


@pytest.fixture(scope="module")
def walk_dir(walk_run: tuple[Path, Path]) -> Path:
    return walk_run[0]


@pytest.fixture(scope="module")
def exported(walk_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("bags")
    assert main(["export", str(walk_dir), "--mcap", str(d / "walk.mcap"),
                 "--joint-trajectory", str(d / "walk.yaml")]) == 0
    assert main(["export", str(walk_dir), "--mcap", str(d / "bag")]) == 0
    return {"file": d / "walk.mcap", "folder": d / "bag", "yaml": d / "walk.yaml"}


def read_bag(folder: Path) -> tuple[dict[str, str], dict[str, list[tuple[int, object]]], object]:
    from rosbags.highlevel import AnyReader

    from passo.export.ros2_messages import TYPESTORE

    with AnyReader([folder], default_typestore=TYPESTORE) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        msgs: dict[str, list[tuple[int, object]]] = {t: [] for t in types}
        order = []
        for conn, t, raw in reader.messages():
            msgs[conn.topic].append((t, reader.deserialize(raw, conn.msgtype)))
            order.append(t)
        qos = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
    assert order == sorted(order)
    return types, msgs, qos


def csv_rows(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path) as f:
        header = next(csv.reader(f))
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def stamp_s(h: object) -> float:
    return h.stamp.sec + h.stamp.nanosec * 1e-9  # type: ignore[attr-defined]


def test_every_topic_has_its_type_and_count(walk_dir: Path, exported: dict[str, Path]) -> None:
    types, msgs, qos = read_bag(exported["folder"])
    assert types == TOPICS
    _, traj = csv_rows(walk_dir / "trajectory.csv")
    _, sim = csv_rows(walk_dir / "sim_trajectory.csv")
    _, cz = csv_rows(walk_dir / "com_zmp.csv")
    phases = json.loads((walk_dir / "summary.json").read_text())["phases"]
    counts = {t: len(v) for t, v in msgs.items()}
    assert counts == {"/robot_description": 1, "/tf_static": 1, "/joint_states": len(traj), "/tf": len(traj),
                      "/footsteps": 1, "/footsteps/path": 1, "/com": len(cz), "/zmp": len(cz),
                      "/support_polygon": len(phases), "/sim/joint_states": len(sim), "/sim/tf": len(sim)}
    from rosbags.interfaces import QosDurability

    assert qos["/robot_description"][0].durability == QosDurability.TRANSIENT_LOCAL
    assert qos["/joint_states"][0].durability == QosDurability.VOLATILE
    meta = (exported["folder"] / "metadata.yaml").read_text()
    assert "storage_identifier: mcap" in meta and "bag.mcap" in meta


def test_joint_positions_base_pose_and_stamps_equal_the_walk_files(walk_dir: Path, exported: dict[str, Path]) -> None:
    _, msgs, _ = read_bag(exported["folder"])
    header, traj = csv_rows(walk_dir / "trajectory.csv")
    names = header[8:]
    js = [m for _, m in msgs["/joint_states"]]
    assert all(list(m.name) == names for m in js)  # type: ignore[attr-defined]
    np.testing.assert_array_equal(np.array([m.position for m in js]), traj[:, 8:])  # type: ignore[attr-defined]
    np.testing.assert_allclose([stamp_s(m.header) for m in js], traj[:, 0], atol=1e-9)  # type: ignore[attr-defined]
    urdf = json.loads((walk_dir / "summary.json").read_text())["robot_urdf"]
    import xml.etree.ElementTree as ET

    root = ET.parse(urdf).getroot()
    children = {c.get("link") for c in root.findall("joint/child")}
    root_link = next(el.get("name") for el in root.findall("link") if el.get("name") not in children)
    tfs = [m.transforms for _, m in msgs["/tf"]]  # type: ignore[attr-defined]
    assert all(len(t) == 1 and t[0].header.frame_id == "world" and t[0].child_frame_id == root_link for t in tfs)
    base = np.array([[t[0].transform.translation.x, t[0].transform.translation.y, t[0].transform.translation.z,
                      t[0].transform.rotation.x, t[0].transform.rotation.y, t[0].transform.rotation.z,
                      t[0].transform.rotation.w] for t in tfs])
    np.testing.assert_array_equal(base, traj[:, 1:8])
    for topic, values in msgs.items():
        log = [t for t, _ in values]
        assert log == sorted(log), topic
        if len(values) > 1:
            assert np.all(np.diff(log) > 0), f"{topic}: stamps not strictly increasing"
    for t, m in msgs["/com"] + msgs["/zmp"] + msgs["/joint_states"] + msgs["/sim/joint_states"]:
        assert abs(t - round(stamp_s(m.header) * 1e9)) <= 1  # type: ignore[attr-defined]
    _, cz = csv_rows(walk_dir / "com_zmp.csv")
    com = np.array([[m.point.x, m.point.y, m.point.z] for _, m in msgs["/com"]])  # type: ignore[attr-defined]
    zmp = np.array([[m.point.x, m.point.y] for _, m in msgs["/zmp"]])  # type: ignore[attr-defined]
    np.testing.assert_array_equal(com, cz[:, 1:4])
    np.testing.assert_array_equal(zmp, cz[:, 4:6])


def test_footsteps_path_markers_and_support_polygons(walk_dir: Path, exported: dict[str, Path]) -> None:
    from matplotlib.path import Path as Polygon2D

    _, msgs, _ = read_bag(exported["folder"])
    plan = json.loads((walk_dir / "footsteps.json").read_text())
    steps = plan["footsteps"]
    path = msgs["/footsteps/path"][0][1].poses  # type: ignore[attr-defined]
    assert len(path) == len(steps)
    for p, s in zip(path, steps):
        yaw = 2 * np.arctan2(p.pose.orientation.z, p.pose.orientation.w)
        assert (p.pose.position.x, p.pose.position.y, p.pose.position.z) == (s["x"], s["y"], s["z"])
        assert np.isclose(np.angle(np.exp(1j * (yaw - s["yaw"]))), 0.0, atol=1e-12)
    markers = msgs["/footsteps"][0][1].markers  # type: ignore[attr-defined]
    assert [mk.id for mk in markers] == list(range(len(steps)))
    feet = json.loads((walk_dir / "summary.json").read_text())["feet"]
    for mk, s in zip(markers, steps):
        rgb = (round(mk.color.r * 255), round(mk.color.g * 255), round(mk.color.b * 255))
        assert rgb == ((40, 110, 230) if s["side"] == "left" else (230, 60, 50))
        pts = np.array([[q.x, q.y] for q in mk.points])
        c, sn = np.cos(s["yaw"]), np.sin(s["yaw"])
        corners = np.array(feet[s["side"]]["sole"]) @ np.array([[c, sn], [-sn, c]]) + [s["x"], s["y"]]
        np.testing.assert_allclose(pts[:-1], corners, atol=1e-12)
        np.testing.assert_array_equal(pts[0], pts[-1])  # closed
    # the ZMP of the plan lies in the support polygon of its phase (its margin is ≥ 0 by the checks)
    polys = [(t, np.array([[q.x, q.y] for q in m.polygon.points])) for t, m in msgs["/support_polygon"]]  # type: ignore[attr-defined]
    t0 = np.array([t for t, _ in polys])
    inside = []
    for t, m in msgs["/zmp"]:
        k = int(np.searchsorted(t0, t, side="right")) - 1
        inside.append(Polygon2D(polys[k][1]).contains_point((m.point.x, m.point.y), radius=-1e-6))  # type: ignore[attr-defined]
    assert np.mean(inside) > 0.97


def test_the_urdf_and_the_static_transforms(walk_dir: Path, exported: dict[str, Path]) -> None:
    _, msgs, _ = read_bag(exported["folder"])
    urdf = Path(json.loads((walk_dir / "summary.json").read_text())["robot_urdf"]).read_text()
    assert msgs["/robot_description"][0][1].data == urdf  # type: ignore[attr-defined]
    import xml.etree.ElementTree as ET

    fixed = [j for j in ET.fromstring(urdf).findall("joint") if j.get("type") == "fixed"]
    tfs = msgs["/tf_static"][0][1].transforms  # type: ignore[attr-defined]
    assert [(t.header.frame_id, t.child_frame_id) for t in tfs] == [
        (j.find("parent").get("link"), j.find("child").get("link")) for j in fixed]


@pytest.mark.parametrize("which", ["export", "walk"])
def test_the_single_mcap_file_decodes_with_the_mcap_reader(exported: dict[str, Path], walk_run: tuple[Path, Path],
                                                           which: str) -> None:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    _, msgs, _ = read_bag(exported["folder"])
    with open(exported["file"] if which == "export" else walk_run[1], "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None
        assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
        assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
        got: dict[str, int] = {}
        first_js = None
        for schema, channel, _message, decoded in reader.iter_decoded_messages():
            assert schema.name == TOPICS[channel.topic]
            got[channel.topic] = got.get(channel.topic, 0) + 1
            if channel.topic == "/joint_states" and first_js is None:
                first_js = decoded
    assert got == {t: len(v) for t, v in msgs.items()}
    np.testing.assert_array_equal(first_js.position, msgs["/joint_states"][0][1].position)  # type: ignore[union-attr, attr-defined]


def test_joint_trajectory_yaml_is_a_joint_trajectory_message(walk_dir: Path, exported: dict[str, Path]) -> None:
    from ruamel.yaml import YAML

    from passo.export.ros2_messages import TYPESTORE

    doc = YAML(typ="safe").load(exported["yaml"].read_text())
    header, traj = csv_rows(walk_dir / "trajectory.csv")
    assert doc["joint_names"] == header[8:] and doc["header"]["frame_id"] == "world"
    pos = np.array([p["positions"] for p in doc["points"]])
    np.testing.assert_array_equal(pos, traj[:, 8:])
    t = np.array([p["time_from_start"]["sec"] + p["time_from_start"]["nanosec"] * 1e-9 for p in doc["points"]])
    np.testing.assert_allclose(t, traj[:, 0], atol=1e-9)
    T = TYPESTORE.types
    P = T["trajectory_msgs/msg/JointTrajectoryPoint"]
    D = T["builtin_interfaces/msg/Duration"]
    pts = [P(positions=np.array(p["positions"]), velocities=np.array(p["velocities"]),
             accelerations=np.zeros(0), effort=np.zeros(0), time_from_start=D(**p["time_from_start"]))
           for p in doc["points"][:3]]
    msg = T["trajectory_msgs/msg/JointTrajectory"](
        header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](**doc["header"]["stamp"]),
                                        frame_id=doc["header"]["frame_id"]),
        joint_names=doc["joint_names"], points=pts)
    assert len(TYPESTORE.serialize_cdr(msg, "trajectory_msgs/msg/JointTrajectory")) > 0
    assert set(doc["points"][0]) == {"positions", "velocities", "accelerations", "effort", "time_from_start"}


def test_path_json_exports_as_a_limb_path(tmp_path: Path) -> None:
    path = {"status": "exact", "planner": "RRTConnect", "group": "left_arm", "joint_names": ["a", "b"],
            "path": [[0.0, 0.0], [0.5, -0.2], [0.5, 0.4]], "base_pose": [0, 0, 0], "fixed_joints": {},
            "time_s": 0.1, "length": 1.2}
    (tmp_path / "path.json").write_text(json.dumps(path))
    assert main(["export", str(tmp_path / "path.json"), "--mcap", str(tmp_path / "limb"),
                 "--joint-trajectory", str(tmp_path / "limb.yaml")]) == 0
    types, msgs, _ = read_bag(tmp_path / "limb")
    assert types == {"/limb_path": "trajectory_msgs/msg/JointTrajectory", "/joint_states": "sensor_msgs/msg/JointState"}
    jt = msgs["/limb_path"][0][1]
    np.testing.assert_array_equal([p.positions for p in jt.points], path["path"])  # type: ignore[attr-defined]
    t = [p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in jt.points]  # type: ignore[attr-defined]
    # rest to rest at 1 rad/s, 2 rad/s²: 0.5 rad takes 0.5 + 0.5 s, then 0.6 rad takes 0.6 + 0.5 s
    np.testing.assert_allclose(t, [0.0, 1.0, 2.1], atol=1e-9)
    assert len(msgs["/joint_states"]) == 3


@pytest.mark.parametrize("breakage", ["missing", "no_summary", "bad_trajectory", "no_urdf", "no_footsteps"])
def test_a_bad_walk_directory_is_one_line_and_no_bag(walk_dir: Path, tmp_path: Path, breakage: str,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    d = tmp_path / "walk"
    if breakage != "missing":
        shutil.copytree(walk_dir, d)
    if breakage == "no_summary":
        (d / "summary.json").unlink()
    elif breakage == "bad_trajectory":
        (d / "trajectory.csv").write_text("time,x\n0,1\n")
    elif breakage == "no_urdf":
        s = json.loads((d / "summary.json").read_text())
        s["robot_urdf"] = str(tmp_path / "gone.urdf")
        (d / "summary.json").write_text(json.dumps(s))
    elif breakage == "no_footsteps":
        (d / "footsteps.json").unlink()
    out = tmp_path / "out"
    out.mkdir()
    assert main(["export", str(d), "--mcap", str(out / "walk.mcap"), "--joint-trajectory", str(out / "w.yaml")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("passo export: error:") and "\n" not in err
    assert list(out.iterdir()) == []


def test_walk_with_an_mcap_in_a_missing_folder_fails_before_walking(tmp_path: Path,
                                                                    capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["walk", "--world", "empty", "--robot", "passo-mini", "--start", "0,0,0", "--goal", "0.3,0,0",
                 "-o", str(tmp_path / "w"), "--mcap", str(tmp_path / "nope" / "w.mcap")]) == 2
    assert "its folder does not exist" in capsys.readouterr().err and not (tmp_path / "w").exists()


def test_link_tf_places_every_link_as_pinocchio_does(walk_dir: Path, tmp_path: Path, mini) -> None:
    """``--link-tf``: composing ``/tf`` from ``world`` to each link gives pinocchio's forward kinematics."""
    from scipy.spatial.transform import Rotation

    from passo.kinematics import frame_pose
    from passo.trajectory import JointTrajectory

    assert main(["export", str(walk_dir), "--mcap", str(tmp_path / "bag"), "--link-tf"]) == 0
    _, msgs, _ = read_bag(tmp_path / "bag")
    traj = JointTrajectory.from_csv(walk_dir / "trajectory.csv")
    ticks = [0, len(traj.time) // 3, len(traj.time) - 1]
    import xml.etree.ElementTree as ET

    urdf = json.loads((walk_dir / "summary.json").read_text())["robot_urdf"]
    links = [el.get("name") for el in ET.parse(urdf).getroot().findall("link")]
    assert len(links) > 10
    for i in ticks:
        tfs = msgs["/tf"][i][1].transforms  # type: ignore[attr-defined]
        parent = {t.child_frame_id: t for t in tfs}
        statics = {t.child_frame_id: t for t in msgs["/tf_static"][0][1].transforms}  # type: ignore[attr-defined]
        parent.update(statics)

        def world_T(link: str, parent: dict = parent) -> np.ndarray:
            T = np.eye(4)
            while link in parent:
                tr = parent[link].transform
                A = np.eye(4)
                A[:3, :3] = Rotation.from_quat([tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w]).as_matrix()
                A[:3, 3] = [tr.translation.x, tr.translation.y, tr.translation.z]
                T = A @ T
                link = parent[link].header.frame_id
            assert link == "world"
            return T

        q = mini.q_from(traj.base[i], traj.reorder(mini.joint_names)[i])
        for link in links:
            M = frame_pose(mini, q, link)
            T = world_T(link)
            np.testing.assert_allclose(T[:3, 3], M.translation, atol=1e-9)
            np.testing.assert_allclose(T[:3, :3], M.rotation, atol=1e-9)
