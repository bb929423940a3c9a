"""The web viewer: Rviz's displays and tools on a viser page.

``Viewer`` owns a viser server, the scene (displays from :mod:`passo.viewer.displays`), the GUI
panel (display toggles and properties, view modes, tools) and the state of an interactive
session: start and goal poses, the robot ghost at the last clicked pose (green free, red in
collision, with the colliding links named), the footstep plan with its anytime improvements,
the walk trajectory and its playback, and the simulated run.

Setting a pose with the mouse (Rviz's "2D Pose Estimate" / "2D Nav Goal"): choose *Set start*
or *Set goal*, click the floor where the robot should stand, then click a second time in the
direction it should face (viser reports clicks, not drags, so the drag of Rviz becomes two
clicks). The pose can also be typed in the panel.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from passo.poses import pose2d
from passo.viewer import displays as D
from passo.viewer.config import DisplayConfig
from passo.viewer.server import check_port_free, warn_if_public
from passo.viewer.walk_data import WalkData

GREEN = (40, 200, 80)
RED = (230, 40, 40)


@dataclass
class PoseCheck:
    """The collision check of the robot standing at a pose."""

    pose: tuple[float, float, float]
    free: bool
    links: list[str] = field(default_factory=list)
    q: np.ndarray | None = None


def _pose3(p: Any) -> tuple[float, float, float] | None:
    return None if p is None else pose2d(p)


def ray_floor_hit(origin: np.ndarray, direction: np.ndarray, z_floor: float = 0.0) -> np.ndarray | None:
    """Where a ray meets the plane ``z = z_floor``; ``None`` when parallel or behind the origin."""
    o, d = np.asarray(origin, dtype=float), np.asarray(direction, dtype=float)
    if abs(d[2]) < 1e-9:
        return None
    t = (z_floor - o[2]) / d[2]
    if t <= 0:
        return None
    return o + t * d


class Viewer:
    """An interactive passo session in the browser.

    Args:
        world: a :class:`passo.world.World` or ``None``.
        robot: a :class:`passo.robot.Robot` or ``None``.
        walk: a loaded walk directory, or ``None``.
        start, goal: initial robot poses ``(x, y, yaw)``.
        config: the display configuration.
        host, port: where the server listens (127.0.0.1 unless told otherwise).
        floor_resolution: cell size of the floor map built from ``world`` [m].
        actions: callables for the tools; defaults use passo's planners (see :meth:`_default_actions`).
    """

    def __init__(self, *, world: Any = None, robot: Any = None, walk: WalkData | None = None,
                 start: tuple[float, float, float] | None = None, goal: tuple[float, float, float] | None = None,
                 config: DisplayConfig | None = None, host: str = "127.0.0.1", port: int = 8080,
                 floor_resolution: float = 0.02, floor_map: Any = None, scenario: Any = None) -> None:
        self.world = world
        self.robot = robot
        self.walk = walk
        self.scenario = scenario
        self.config = config or DisplayConfig()
        self.host, self.port = host, port
        self.start_pose: tuple[float, float, float] | None = _pose3(start)
        self.goal_pose: tuple[float, float, float] | None = _pose3(goal)
        self.floor_map = floor_map
        if self.floor_map is None and world is not None:
            self.floor_map = world.floor_map(resolution=floor_resolution)
        self.server: Any = None
        self.handles: dict[str, list[Any]] = {}
        self.last_check: PoseCheck | None = None
        self.plan_data: dict[str, Any] | None = walk.footsteps if walk is not None else None
        self.plan_history: list[dict[str, Any]] = []
        self.trajectory = walk.trajectory if walk is not None else None
        self.sim_trajectory = walk.sim_trajectory if walk is not None else None
        self.time_now = 0.0
        self._click_stage: tuple[str, np.ndarray] | None = None
        self._mode = "none"
        self._play_thread: threading.Thread | None = None
        self._playing = threading.Event()
        self._lock = threading.RLock()
        self.robot_view: Any = None
        self.ghost_view: Any = None
        self.status_text: Any = None
        self.events: list[str] = []

    # --- lifecycle -------------------------------------------------------------------------

    def start(self) -> str:
        """Start the server (after checking the port) and build the scene; returns the URL."""
        import viser

        check_port_free(self.host, self.port)
        warn_if_public(self.host)
        self.server = viser.ViserServer(host=self.host, port=self.port, label="passo", verbose=False)
        self.server.scene.set_up_direction("+z")
        # shadows cost a lot under software WebGL (SSH sessions, headless tests) and add little here
        self.server.scene.configure_default_lights(cast_shadow=False)
        # reflections of the default environment map wash colours out at grazing angles
        self.server.scene.configure_environment_map(hdri=None)
        self.server.scene.configure_fog(1.0, 100.0, enabled=False)  # fog fades a whole building out
        self._build_scene()
        self._build_gui()
        self.server.scene.on_click()(self._on_click)
        self.server.on_client_connect(self._on_connect)
        return self.url

    @property
    def url(self) -> str:
        host = "localhost" if self.host in ("127.0.0.1", "localhost") else self.host
        return f"http://{host}:{self.port}/"

    def stop(self) -> None:
        self._playing.clear()
        if self.server is not None:
            self.server.stop()
            self.server = None

    # --- scene -----------------------------------------------------------------------------

    def _center(self) -> np.ndarray:
        if self.floor_map is not None:
            return np.asarray(self.floor_map.bounds, dtype=float).mean(axis=0)
        return np.zeros(2)

    def _build_scene(self) -> None:
        scene = self.server.scene
        cfg = self.config
        self.handles["grid"] = D.draw_grid(scene, cfg.grid, tuple(self._center()))
        if self.floor_map is not None:
            self.handles["map"] = D.draw_map(scene, self.floor_map, cfg.map)
        if self.world is not None:
            centers, sizes = self._octree_cells()
            self.handles["octree"] = D.draw_octree(scene, centers, sizes, cfg.octree, self._floor_z())
        if self.robot is not None:
            self._build_robot()
        self._draw_markers()

    def _floor_z(self) -> float:
        if self.floor_map is not None:
            h = np.asarray(self.floor_map.height, dtype=float)
            if np.any(np.isfinite(h)):
                return float(np.nanmin(h))
        return 0.0

    def _octree_cells(self) -> tuple[np.ndarray, np.ndarray | float]:
        cells = self.world.occupied_centers()
        if isinstance(cells, tuple):
            return cells[0], cells[1]
        return np.asarray(cells), float(self.world.resolution)

    def _build_robot(self) -> None:
        from passo.viewer.robot_view import RobotView

        if self.robot_view is not None:
            self.robot_view.remove()
        rm = self.config.robot_model
        geom = self.robot.visual_model if rm.geometry == "visual" else self.robot.collision_model
        self.robot_view = RobotView(self.server.scene, self.robot.model, geom, "/robot", opacity=rm.alpha)
        self.robot_view.set_visible(rm.enabled)
        self.robot_view.update(self.current_q())
        self._draw_tf()

    def current_q(self) -> np.ndarray:
        """The configuration shown now: the trajectory at ``time_now``, else standing at the start."""
        traj = self._shown_trajectory()
        if traj is not None:
            return self._q_at_time(traj, self.time_now)
        pose = self.start_pose or (0.0, 0.0, 0.0)
        return self.standing_q(pose)

    def _shown_trajectory(self) -> Any:
        if getattr(self, "_show_sim", False) and self.sim_trajectory is not None:
            return self.sim_trajectory
        return self.trajectory

    def _q_at_time(self, traj: Any, t: float) -> np.ndarray:
        i = int(np.clip(np.searchsorted(traj.time, t), 0, len(traj) - 1))
        cached = getattr(self, "_reordered", None)
        if cached is None or cached[0] is not traj:  # reorder the columns once per trajectory
            cached = (traj, traj.reorder(list(self.robot.joint_names)))
            self._reordered = cached
        return np.asarray(self.robot.q_from(traj.base[i], cached[1][i]))

    def standing_q(self, pose: tuple[float, float, float]) -> np.ndarray:
        """The standing configuration with the robot's stance centred at ``(x, y, yaw)``."""
        x, y, yaw = pose
        q = np.array(self.robot.q_from((x, y, yaw)), dtype=float, copy=True)
        if self.floor_map is not None and bool(self.floor_map.in_bounds(np.array([x, y]))):
            h = float(self.floor_map.height_at(np.array([x, y])))
            q[2] += h if np.isfinite(h) else 0.0
        return q

    def _draw_tf(self) -> None:
        import pinocchio as pin

        for h in self.handles.pop("tf", []):
            h.remove()
        if self.robot is None or not self.config.tf.enabled:
            return
        model = self.robot.model
        data = model.createData()
        pin.framesForwardKinematics(model, data, self.current_q())
        names, Ts, parents = [], [], []
        body = [i for i, f in enumerate(model.frames) if f.type == pin.FrameType.BODY]
        index = {fid: k for k, fid in enumerate(body)}
        for fid in body:
            f = model.frames[fid]
            names.append(f.name)
            Ts.append(data.oMf[fid].homogeneous)
            parent_joint = model.parents[f.parentJoint] if f.parentJoint > 0 else -1
            pf = next((k for k, b in enumerate(body) if model.frames[b].parentJoint == parent_joint), -1) if parent_joint >= 0 else -1
            parents.append(pf if pf != index[fid] else -1)
        self.handles["tf"] = D.draw_tf(self.server.scene, names, Ts, parents, self.config.tf)

    def _draw_markers(self) -> None:
        scene = self.server.scene
        m = self.config.markers
        for key in ("footsteps", "com", "zmp", "support", "odometry"):
            for h in self.handles.pop(key, []):
                h.remove()
        if self.plan_data is not None:
            self.handles["footsteps"] = D.draw_footsteps(
                scene, self.plan_data["footsteps"], self.plan_data["feet"],
                visible=m.enabled and m.footsteps)
        cz = getattr(self, "com_zmp", None)
        if cz is None and self.walk is not None:
            cz = self.walk.com_zmp
        if cz is not None:
            self.handles["com"] = D.draw_trace(scene, "/markers/com", cz[:, 1:4], D.COM_COLOR, visible=m.enabled and m.com_trace)
            zmp = np.column_stack([cz[:, 4:6], np.full(len(cz), 0.004)])
            self.handles["zmp"] = D.draw_trace(scene, "/markers/zmp", zmp, D.ZMP_COLOR, visible=m.enabled and m.zmp_trace)
        traj = self._shown_trajectory()
        if traj is not None:
            self.handles["odometry"] = D.draw_odometry(scene, traj.base[:, :3], self.config.odometry)

    # --- GUI ----------------------------------------------------------------------------------

    def _build_gui(self) -> None:
        from passo.viewer.gui import build_gui

        build_gui(self)

    def _on_connect(self, client: Any) -> None:
        self.apply_view(self.config.view, client)

    def apply_view(self, view: str, client: Any | None = None) -> None:
        """Orbit (default), first person (from the robot's head height), or top-down."""
        self.config.view = view
        clients = [client] if client is not None else list(self.server.get_clients().values())
        c = self._center()
        extent = 4.0
        if self.floor_map is not None:
            b = np.asarray(self.floor_map.bounds)
            extent = float(max(b[1] - b[0]))
        for cl in clients:
            cam = cl.camera
            if view == "top_down":
                fov = 0.6
                cam.fov = fov
                cam.position = (float(c[0]), float(c[1]) - 1e-3, 0.62 * extent / np.tan(fov / 2))
                cam.look_at = (float(c[0]), float(c[1]), 0.0)
                cam.up_direction = (0.0, 1.0, 0.0)
            elif view == "first_person" and self.robot is not None:
                pose = self.start_pose or (0.0, 0.0, 0.0)
                h = float(getattr(self.robot.humanoid, "height", 0.4))
                cam.position = (pose[0], pose[1], 0.95 * h)
                cam.look_at = (pose[0] + np.cos(pose[2]), pose[1] + np.sin(pose[2]), 0.8 * h)
                cam.up_direction = (0.0, 0.0, 1.0)
                cam.fov = 1.2
            else:
                cam.position = (float(c[0]) - 0.6 * extent, float(c[1]) - 0.8 * extent, 0.7 * extent)
                cam.look_at = (float(c[0]), float(c[1]), 0.0)
                cam.up_direction = (0.0, 0.0, 1.0)
                cam.fov = 0.9

    def look_at_point(self, xy: tuple[float, float], height: float = 3.0) -> None:
        """Put every client's camera straight above ``xy`` (used to click a known floor point)."""
        for cl in self.server.get_clients().values():
            cl.camera.position = (float(xy[0]), float(xy[1]) - 1e-4, float(height))
            cl.camera.look_at = (float(xy[0]), float(xy[1]), 0.0)
            cl.camera.up_direction = (0.0, 1.0, 0.0)

    # --- tools ---------------------------------------------------------------------------------

    def set_mode(self, mode: str) -> None:
        """``"start"``, ``"goal"`` or ``"none"``: what the next floor click sets."""
        self._mode = mode
        self._click_stage = None

    def _on_click(self, event: Any) -> None:
        if self._mode not in ("start", "goal") or self.server is None:
            return
        z0 = 0.0
        hit = ray_floor_hit(np.asarray(event.ray_origin), np.asarray(event.ray_direction), z0)
        if hit is None:
            return
        self.handle_floor_click(float(hit[0]), float(hit[1]))

    def handle_floor_click(self, x: float, y: float) -> PoseCheck | None:
        """A click on the floor at ``(x, y)``: the first places the pose, the second sets its heading."""
        with self._lock:
            if self._click_stage is None:
                yaw = 0.0
                prev = self.start_pose if self._mode == "start" else self.goal_pose
                if prev is not None:
                    yaw = prev[2]
                self._click_stage = (self._mode, np.array([x, y]))
                return self.set_pose(self._mode, (x, y, yaw))
            kind, p = self._click_stage
            self._click_stage = None
            d = np.array([x, y]) - p
            yaw = float(np.arctan2(d[1], d[0])) if np.linalg.norm(d) > 1e-6 else 0.0
            return self.set_pose(kind, (float(p[0]), float(p[1]), yaw))

    def set_pose(self, kind: str, pose: tuple[float, float, float]) -> PoseCheck | None:
        """Set the start or the goal; draws the ghost green or red after the collision check."""
        pose = (float(pose[0]), float(pose[1]), float(pose[2]))
        if kind == "start":
            self.start_pose = pose
        else:
            self.goal_pose = pose
        if self.server is None:  # stopped while a click was on its way
            return None
        self._draw_pose_arrow(kind, pose)
        if self.robot is None:
            return None
        check = self.check_pose(pose)
        self.last_check = check
        self._draw_ghost(check)
        self.log(f"{kind} set to x={pose[0]:.3f} y={pose[1]:.3f} yaw={pose[2]:.2f}: "
                 + ("collision-free" if check.free else "IN COLLISION: " + ", ".join(check.links)))
        return check

    def check_pose(self, pose: tuple[float, float, float]) -> PoseCheck:
        """Is the robot, standing at ``pose``, in collision with the world or itself?"""
        from passo.viewer.actions import check_pose

        return check_pose(self, pose)

    def _draw_pose_arrow(self, kind: str, pose: tuple[float, float, float]) -> None:
        for h in self.handles.pop(f"pose_{kind}", []):
            h.remove()
        x, y, yaw = pose
        L = 0.15
        color = (40, 160, 255) if kind == "start" else (255, 0, 200)
        seg = np.array([[[x, y, 0.01], [x + L * np.cos(yaw), y + L * np.sin(yaw), 0.01]]], dtype=np.float32)
        cols = np.tile(np.array(color, dtype=np.uint8), (1, 2, 1))
        h1 = self.server.scene.add_line_segments(f"/tools/{kind}_arrow", seg, cols, thickness=0.012)
        h2 = self.server.scene.add_label(f"/tools/{kind}_label", kind, position=(x, y, 0.03))
        self.handles[f"pose_{kind}"] = [h1, h2]

    def _draw_ghost(self, check: PoseCheck) -> None:
        from passo.viewer.robot_view import RobotView

        color = GREEN if check.free else RED
        if self.ghost_view is None:
            self.ghost_view = RobotView(self.server.scene, self.robot.model, self.robot.collision_model,
                                        "/ghost", color=color, opacity=0.6)
        elif self.ghost_view._color != color:
            self.ghost_view.set_style(color=color, opacity=0.6)
        self.ghost_view.update(check.q if check.q is not None else self.standing_q(check.pose))
        for h in self.handles.pop("ghost_label", []):
            h.remove()
        text = "free" if check.free else "collision: " + ", ".join(check.links[:6])
        h = self.server.scene.add_label("/ghost_label", text, position=(check.pose[0], check.pose[1],
                                                                        float(getattr(self.robot.humanoid, "height", 0.4)) + 0.05))
        self.handles["ghost_label"] = [h]

    @property
    def ghost_color(self) -> tuple[int, int, int] | None:
        """The ghost's colour now (``GREEN``/``RED``), ``None`` when there is no ghost."""
        return None if self.ghost_view is None else self.ghost_view._color

    def log(self, text: str) -> None:
        self.events.append(text)
        if self.status_text is not None:
            self.status_text.content = "\n\n".join(self.events[-4:])

    def plan(self) -> Any:
        """Plan footsteps from start to goal, drawing every anytime improvement as it comes."""
        from passo.viewer.actions import plan_footsteps

        self.plan_history = []

        def on_solution(sol: Any) -> None:
            self.plan_history.append({"epsilon": sol.epsilon, "cost": sol.cost, "time_s": sol.time_s})
            self.log(f"ARA* solution: epsilon={sol.epsilon:.2f} cost={sol.cost:.3f} at {sol.time_s * 1000:.0f} ms")
            path = getattr(sol, "footsteps", None)
            if path:
                self.plan_data = {"footsteps": path, "feet": self._feet()}
                self._draw_markers()

        self.log("planning footsteps …")
        plan = plan_footsteps(self, on_solution)
        self.plan_obj = plan
        if not plan.found:
            self.log(f"footstep plan: {plan.status}")
            return plan
        self.plan_data = plan.to_dict()
        self._draw_markers()
        self.log(f"footstep plan: {plan.status}, {len(plan.footsteps)} footsteps, cost {plan.cost:.3f}, "
                 f"epsilon {plan.epsilon:.2f}, {plan.planning_time_s * 1000:.0f} ms")
        return plan

    def build_walk(self) -> Any:
        """Walk the footstep plan: CoM/ZMP pattern, whole-body joint trajectory, checks."""
        from passo.viewer.actions import build_walk

        self.log("walking: pattern generator + whole-body IK …")
        outcome = build_walk(self)
        self.walk_outcome = outcome
        self.trajectory = outcome.body.trajectory
        plan = outcome.plan
        self.com_zmp = np.column_stack([plan.time, plan.com, plan.zmp])
        self.time_now = float(self.trajectory.time[0])
        self._update_time_slider()
        self._draw_markers()
        self.show_time(self.time_now)
        self.log(f"walk: {len(self.trajectory)} ticks, {self.trajectory.duration:.2f} s, ZMP margin "
                 f"{outcome.zmp.min_margin * 1000:.1f} mm, collision-free: {outcome.collisions.free}")
        return outcome

    def simulate(self) -> Any:
        """Run the physics on the walk and switch playback to what really happened."""
        from passo.simulation.walk_dir import simulated_trajectory
        from passo.viewer.actions import simulate

        if getattr(self, "walk_outcome", None) is None:
            self.build_walk()
        self.log("simulating (MuJoCo) …")
        result = simulate(self, self.walk_outcome)
        self.sim_result = result
        self.sim_trajectory = simulated_trajectory(result, self.robot.joint_names)
        self._show_sim = True
        self.time_now = float(self.sim_trajectory.time[0])
        self._update_time_slider()
        self._draw_markers()
        self.show_time(self.time_now)
        self.log(f"simulation: {'FELL' if result.fell else 'stayed up'}, final error {result.goal_error_m * 100:.1f} cm, "
                 f"max tilt {np.degrees(result.max_tilt_rad):.1f} deg, {result.realtime_factor:.1f}x real time")
        return result

    def _update_time_slider(self) -> None:
        slider = getattr(self, "gui", {}).get("time")
        traj = self._shown_trajectory()
        if slider is not None and traj is not None:
            slider.min = float(traj.time[0])
            slider.max = float(traj.time[-1])
            slider.value = float(self.time_now)

    def _feet(self) -> dict[str, Any]:
        legs = self.robot.humanoid.legs
        return {side: {"frame": legs[side].foot_frame, "sole": np.asarray(legs[side].sole).tolist()} for side in legs}

    # --- playback ------------------------------------------------------------------------------

    def show_time(self, t: float) -> None:
        """Pose the robot at time ``t`` of the shown trajectory."""
        with self._lock:
            self.time_now = float(t)
            if self.robot_view is not None:
                self.robot_view.update(self.current_q())

    def play(self, speed: float = 1.0, on_tick: Callable[[float], None] | None = None) -> None:
        """Animate the shown trajectory in a background thread (stops at its end or on :meth:`pause`)."""
        traj = self._shown_trajectory()
        if traj is None or self._playing.is_set():
            return
        self._playing.set()

        def run() -> None:
            t0_wall = time.perf_counter()
            t_start = self.time_now if self.time_now < traj.time[-1] else float(traj.time[0])
            while self._playing.is_set():
                t = t_start + speed * (time.perf_counter() - t0_wall)
                if t >= traj.time[-1]:
                    t = float(traj.time[-1])
                self.show_time(t)
                if on_tick is not None:
                    on_tick(t)
                if t >= traj.time[-1]:
                    break
                time.sleep(1 / 30)
            self._playing.clear()

        self._play_thread = threading.Thread(target=run, daemon=True)
        self._play_thread.start()

    def pause(self) -> None:
        self._playing.clear()
