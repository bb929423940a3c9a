"""The viewer's side panel: displays with their properties, views, tools and playback.

Kept apart from :mod:`passo.viewer.app` so the app's logic (what a click or a button does)
can be driven and tested without a browser; this module only wires widgets to it.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from passo.errors import PassoError
from passo.viewer.config import DisplayConfig


def build_gui(v: Any) -> None:
    """Add every panel of the viewer ``v`` (a :class:`passo.viewer.app.Viewer`)."""
    gui = v.server.gui
    cfg = v.config
    v.gui = {}

    with gui.add_folder("Tools", order=0):
        mode = gui.add_dropdown("Click sets", ("nothing", "start", "goal"), initial_value="nothing",
                                hint="then click the floor: first the position, then the heading")
        mode.on_update(lambda _: v.set_mode({"nothing": "none"}.get(mode.value, mode.value)))
        v.gui["mode"] = mode
        for kind in ("start", "goal"):
            pose = getattr(v, f"{kind}_pose") or (0.0, 0.0, 0.0)
            txt = gui.add_text(f"{kind} x,y,yaw", ",".join(f"{p:.3f}" for p in pose))
            v.gui[f"{kind}_text"] = txt

            def _typed(_: Any, kind: str = kind, txt: Any = txt) -> None:
                try:
                    x, y, yaw = (float(s) for s in txt.value.split(","))
                except ValueError:
                    v.log(f"{kind}: type x,y,yaw as three numbers")
                    return
                v.set_pose(kind, (x, y, yaw))
            txt.on_update(_typed)
        plan_btn = gui.add_button("Plan footsteps", hint="ARA* from start to goal; shows each improvement")
        walk_btn = gui.add_button("Walk", hint="pattern generator + whole-body IK on the plan")
        sim_btn = gui.add_button("Simulate", hint="MuJoCo physics; plays what really happened")
        plan_btn.on_click(lambda _: _guard(v, v.plan))
        walk_btn.on_click(lambda _: _guard(v, v.build_walk))
        sim_btn.on_click(lambda _: _guard(v, v.simulate))
        v.status_text = gui.add_markdown("Choose *Click sets: start* or *goal*, then click the floor.")

    with gui.add_folder("Playback", order=1):
        t_end = float(v.trajectory.time[-1]) if v.trajectory is not None else 1.0
        slider = gui.add_slider("time [s]", 0.0, max(t_end, 1e-3), 0.005, 0.0)
        slider.on_update(lambda _: v.show_time(slider.value))
        v.gui["time"] = slider
        play = gui.add_button("Play")
        pause = gui.add_button("Pause")
        show = gui.add_dropdown("show", ("planned", "simulated"), initial_value="planned")

        def _tick(t: float) -> None:
            slider.value = t
        play.on_click(lambda _: v.play(on_tick=_tick))
        pause.on_click(lambda _: v.pause())

        def _show(_: Any) -> None:
            v._show_sim = show.value == "simulated"
            v.show_time(slider.value)
            v._draw_markers()
        show.on_update(_show)

    with gui.add_folder("View", order=2):
        view = gui.add_dropdown("camera", DisplayConfig.VIEWS, initial_value=cfg.view)
        view.on_update(lambda _: v.apply_view(view.value))

    with gui.add_folder("Displays", order=3):
        _display_grid(v)
        _display_map(v)
        _display_octree(v)
        _display_robot(v)
        _display_tf(v)
        _display_markers(v)
        _display_odometry(v)
        _config_files(v)


def _guard(v: Any, fn: Any) -> None:
    try:
        fn()
    except PassoError as e:
        v.log(f"error: {e}")


def _toggle(v: Any, key: str, props: Any, label: str) -> None:
    cb = v.server.gui.add_checkbox(label, props.enabled)

    def _set(_: Any) -> None:
        props.enabled = cb.value
        for h in v.handles.get(key, []):
            h.visible = cb.value
        if key == "robot" and v.robot_view is not None:
            v.robot_view.set_visible(cb.value)
        if key == "tf":
            v._draw_tf()
    cb.on_update(_set)
    v.gui[f"{key}_enabled"] = cb


def _display_grid(v: Any) -> None:
    from passo.viewer import displays as D

    g = v.server.gui
    p = v.config.grid
    with g.add_folder("Grid", expand_by_default=False):
        _toggle(v, "grid", p, "Grid")
        count = g.add_slider("cell count", 2, 200, 1, p.cell_count)
        size = g.add_number("cell size [m]", p.cell_size, min=0.01, max=10.0, step=0.01)
        color = g.add_rgb("color", p.color)
        alpha = g.add_slider("alpha", 0.0, 1.0, 0.05, p.alpha)
        plane = g.add_dropdown("plane", ("xy", "xz", "yz"), initial_value=p.plane)

        def _redraw(_: Any) -> None:
            p.cell_count, p.cell_size, p.color = int(count.value), float(size.value), tuple(color.value)
            p.alpha, p.plane = float(alpha.value), plane.value
            for h in v.handles.pop("grid", []):
                h.remove()
            v.handles["grid"] = D.draw_grid(v.server.scene, p, v._center())
        for w in (count, size, color, alpha, plane):
            w.on_update(_redraw)


def _display_map(v: Any) -> None:
    from passo.viewer import displays as D

    if v.floor_map is None:
        return
    g = v.server.gui
    p = v.config.map
    with g.add_folder("Map", expand_by_default=False):
        _toggle(v, "map", p, "Map")
        alpha = g.add_slider("alpha", 0.0, 1.0, 0.05, p.alpha)
        dist = g.add_checkbox("distance field", p.show_distance)

        def _redraw(_: Any) -> None:
            p.alpha, p.show_distance = float(alpha.value), bool(dist.value)
            for h in v.handles.pop("map", []):
                h.remove()
            v.handles["map"] = D.draw_map(v.server.scene, v.floor_map, p)
        alpha.on_update(_redraw)
        dist.on_update(_redraw)


def _display_octree(v: Any) -> None:
    from passo.viewer import displays as D

    if v.world is None:
        return
    g = v.server.gui
    p = v.config.octree
    with g.add_folder("Octree", expand_by_default=False):
        _toggle(v, "octree", p, "Occupied cells")
        alpha = g.add_slider("alpha", 0.05, 1.0, 0.05, p.alpha)
        cmap = g.add_dropdown("colour by height", ("viridis", "turbo", "plasma", "gray"), initial_value=p.colormap)
        floor = g.add_checkbox("hide floor cells", p.hide_floor)

        def _redraw(_: Any) -> None:
            p.alpha, p.colormap, p.hide_floor = float(alpha.value), cmap.value, bool(floor.value)
            for h in v.handles.pop("octree", []):
                h.remove()
            centers, sizes = v._octree_cells()
            v.handles["octree"] = D.draw_octree(v.server.scene, centers, sizes, p, v._floor_z())
        alpha.on_update(_redraw)
        cmap.on_update(_redraw)
        floor.on_update(_redraw)


def _display_robot(v: Any) -> None:
    if v.robot is None:
        return
    g = v.server.gui
    p = v.config.robot_model
    with g.add_folder("RobotModel", expand_by_default=False):
        _toggle(v, "robot", p, "Robot")
        geom = g.add_dropdown("geometry", ("visual", "collision"), initial_value=p.geometry)
        alpha = g.add_slider("alpha", 0.05, 1.0, 0.05, p.alpha)

        def _rebuild(_: Any) -> None:
            p.geometry, p.alpha = geom.value, float(alpha.value)
            v._build_robot()
        geom.on_update(_rebuild)
        alpha.on_update(_rebuild)


def _display_tf(v: Any) -> None:
    if v.robot is None:
        return
    g = v.server.gui
    p = v.config.tf
    with g.add_folder("TF", expand_by_default=False):
        _toggle(v, "tf", p, "TF")
        names = g.add_checkbox("names", p.show_names)
        axes = g.add_checkbox("axes", p.show_axes)
        arrows = g.add_checkbox("arrows to parents", p.show_arrows)

        def _redraw(_: Any) -> None:
            p.show_names, p.show_axes, p.show_arrows = names.value, axes.value, arrows.value
            v._draw_tf()
        for w in (names, axes, arrows):
            w.on_update(_redraw)


def _display_markers(v: Any) -> None:
    g = v.server.gui
    p = v.config.markers
    with g.add_folder("Markers", expand_by_default=False):
        boxes = {k: g.add_checkbox(k.replace("_", " "), getattr(p, k))
                 for k in ("enabled", "footsteps", "com_trace", "zmp_trace", "support_polygons")}

        def _redraw(_: Any) -> None:
            for k, b in boxes.items():
                setattr(p, k, bool(b.value))
            v._draw_markers()
        for b in boxes.values():
            b.on_update(_redraw)


def _display_odometry(v: Any) -> None:
    g = v.server.gui
    p = v.config.odometry
    with g.add_folder("Odometry", expand_by_default=False):
        _toggle(v, "odometry", p, "Odometry")
        keep = g.add_slider("keep", 10, 5000, 10, p.keep)

        def _redraw(_: Any) -> None:
            p.keep = int(keep.value)
            v._draw_markers()
        keep.on_update(_redraw)


def _config_files(v: Any) -> None:
    g = v.server.gui
    with g.add_folder("Configuration", expand_by_default=False):
        save = g.add_button("Download display config (JSON)")
        upload = g.add_upload_button("Load display config", mime_type="application/json")

        def _save(event: Any) -> None:
            path = Path(tempfile.mkdtemp()) / "passo-view.json"
            v.config.save(path)
            event.client.send_file_download("passo-view.json", path.read_bytes())
        save.on_click(_save)

        def _load(_: Any) -> None:
            f = upload.value
            tmp = Path(tempfile.mkdtemp()) / "upload.json"
            tmp.write_bytes(f.content)
            try:
                v.config = DisplayConfig.load(tmp)
            except PassoError as e:
                v.log(f"error: {e}")
                return
            v.log(f"loaded display configuration {f.name}")
            v.server.scene.reset()
            v.handles.clear()
            v.robot_view = None
            v.ghost_view = None
            v._build_scene()
        upload.on_upload(_load)
