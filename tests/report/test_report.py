"""The walk's pictures and report.html: every picture written and readable, every check shown."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from passo.pipeline import build_summary, walk_footsteps
from passo.report import plot_stages, write_pictures, write_report
from passo.walking import WalkingParams, footsteps_from_parameters

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def outcome():
    from passo.robot import load_robot

    robot = load_robot("passo-mini")
    spec = robot.humanoid
    w = spec.foot_separation
    steps = footsteps_from_parameters([(0.0, w, 0.0)] + [(0.05, w, 0.1)] * 4)
    out = walk_footsteps(robot, steps, WalkingParams(generator="preview"))
    out.robot = robot
    out.summary = build_summary(out, None)
    return out


def test_pictures_are_written_and_are_pngs(outcome, tmp_path: Path) -> None:
    pics = write_pictures(outcome, tmp_path)
    assert {"com_zmp_plane.png", "com_zmp_time.png", "joints.png", "stages.png"} <= set(pics)
    for name in pics:
        data = (tmp_path / name).read_bytes()
        assert data[:8] == PNG and len(data) > 10_000
    plot_stages({"a": 0.1, "b": 2.0}, tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 5_000


def test_report_shows_every_check_and_picture(outcome, tmp_path: Path) -> None:
    write_pictures(outcome, tmp_path)
    summary = dict(outcome.summary, simulation={"fell": True, "goal_error_m": 0.4, "max_tilt_rad": 1.2,
                                                "realtime_factor": 5.0})
    outcome.summary = summary
    page = write_report(outcome, tmp_path).read_text()
    for text in ("multibody ZMP inside the support polygon", "collision-free", "joint limits",
                 "CoM tracking", "feet on their planned poses", "physics simulation", "FELL",
                 "Time per stage", "Walking parameters"):
        assert text in page, text
    for png in tmp_path.glob("*.png"):
        assert f'src="{png.name}"' in page
    assert page.count("<tr") >= 12
    m = outcome.summary["zmp_margin_min_m"]
    assert f"{1000 * m:.1f} mm" in page
    assert np.isfinite(m)
