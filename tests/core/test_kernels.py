"""``python -m passo.kernels`` compiles (or loads) every numba kernel and says so per kernel."""

from __future__ import annotations

import subprocess
import sys

from passo import kernels


def test_every_kernel_module_is_warmed_up_and_named() -> None:
    names = [what for what, _ in kernels.KERNELS]
    assert len(names) == len(set(names)) >= 4
    kernels.compile_all()
    from passo.collision import _convex_kernels, _sphere_kernels
    from passo.footsteps import search_kernel, slack_field
    from passo.kinematics import leg_ik_numba
    from passo.planning import pair_grid
    from passo.planning.planners.kpiece import grid

    for dispatcher in (search_kernel.improve, leg_ik_numba.solve_numerical_batch, slack_field.slack_dijkstra,
                       _convex_kernels.scene_frame, _sphere_kernels.check_rows, pair_grid._uncertified,
                       pair_grid._prove, grid._select_cell):
        assert dispatcher.signatures, f"{dispatcher.__name__} was not compiled"


def test_module_runs_and_reports_each_stage() -> None:
    out = subprocess.run([sys.executable, "-m", "passo.kernels"], capture_output=True, text=True, check=True)
    assert "numba kernels ready" in out.stdout
    for what, _ in kernels.KERNELS:
        assert f"numba kernels: {what}: done" in out.stderr
