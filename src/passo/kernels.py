"""Compile passo's numba kernels once, ahead of the first run: ``python -m passo.kernels``.

A few inner loops are compiled with numba (``@numba.njit(cache=True)``) because there numpy's
per-call overhead, not arithmetic, sets the speed: the footstep planner's ARA* loop, the
many-object collision scene (grid broad phase + GJK), the batched sphere check, the numerical
leg IK and the planning pair certificates. numba compiles a kernel the first time it is called
on a machine and caches the machine code next to the module (``__pycache__/*.nbi``, ``*.nbc``);
later processes load it in milliseconds. The first compilation costs ~1 min on a 2-core machine
in all, so ``make install`` / ``make demo`` run this module once after installing, and
``passo demo`` does not pay it. Calling it again only loads the cache.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from passo.progress import stage


def _footsteps() -> None:
    from passo.footsteps.compiled_search import warm_up

    warm_up()


def _leg_ik() -> None:
    from passo.kinematics.leg_ik_numba import warm_up

    warm_up()


def _moving_scene() -> None:
    from passo.collision.moving_scene import _warm_up

    _warm_up()


def _sphere_check() -> None:
    from passo.collision import SphereCollisionChecker
    from passo.robot import BUILTIN_ROBOTS, load_robot

    # any robot will do: the compiled path warms up on construction
    SphereCollisionChecker(load_robot(next(iter(BUILTIN_ROBOTS))))


def _pair_certificates() -> None:
    import numpy as np

    from passo.planning.pair_grid import _uncertified

    ints, floats = np.zeros((1, 1), dtype=np.int64), np.ones((1, 1))  # the set-up's dtypes
    _uncertified(np.zeros((2, 1)), ints, floats, floats, floats, ints, np.zeros(1, dtype=np.int64),
                 floats, np.ones(1), 0.0)


def _limb_planning() -> None:
    from passo.planning.benchmark.problems import load_problem

    # the built-in arm around a box: the limb check's proofs, the certificates, KPIECE's grid
    load_problem("arm_box").default("KPIECE1", 1.0, 0)


#: (what, function) in the order they are compiled.
KERNELS: tuple[tuple[str, Callable[[], None]], ...] = (
    ("footstep search", _footsteps),
    ("numerical leg IK", _leg_ik),
    ("sphere collision check", _sphere_check),
    ("many-object collision scene", _moving_scene),
    ("planning pair certificates", _pair_certificates),
    ("limb planning: proofs, KPIECE grid", _limb_planning),
)


def compile_all() -> float:
    """Compile (or load from numba's cache) every kernel; returns the seconds it took."""
    t0 = time.perf_counter()
    for what, fn in KERNELS:
        with stage(f"numba kernels: {what}"):
            fn()
    return time.perf_counter() - t0


if __name__ == "__main__":
    print(f"numba kernels ready ({compile_all():.1f} s)")
