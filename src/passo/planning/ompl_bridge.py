"""The same problem through OMPL's own Python package (2.x, ``import ompl``): cross-check and
benchmark anchor.

OMPL's geometric planners that its Python package exposes and passo also has are run on a
:class:`~passo.planning.problem.MotionProblem` with the same validity function, called one
state at a time (OMPL's StateValidityChecker interface), the same longest valid segment
fraction and OMPL's default settings. Real vectors, SE(2) and SE(3) map to OMPL's spaces; a
joint group maps to a RealVectorStateSpace, or, when it has continuous joints, to a compound
of one-dimensional real vector and SO(2) spaces (OMPL's compound metric is then the sum of the
joints' distances where passo's is their Euclidean norm).
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator

import numpy as np

from passo.errors import InvalidArgument, UnknownName
from passo.planning.problem import MotionProblem
from passo.planning.result import PlannerStats, PlannerStatus, PlanResult
from passo.planning.spaces.base import StateSpace
from passo.planning.spaces.compound import SE2Space, SE3Space
from passo.planning.spaces.joint_group import JointGroupSpace
from passo.planning.spaces.real_vector import RealVectorSpace

#: passo planners that OMPL's Python package has too
OMPL_PLANNERS = ("PRM", "RRT", "RRTConnect", "KPIECE1", "BKPIECE1", "LBKPIECE1", "RRTstar", "PRMstar")


def _ompl():
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    return ob, og, ou


def _bounds(ob, low: np.ndarray, high: np.ndarray):
    b = ob.RealVectorBounds(len(low))
    for i, (lo, hi) in enumerate(zip(low, high)):
        b.setLow(i, float(lo))
        b.setHigh(i, float(hi))
    return b


def ompl_space(space: StateSpace):
    """``(ompl_space, to_numpy(state) -> (dim,), set_state(state, x))`` for a passo space."""
    ob, _, _ = _ompl()
    if isinstance(space, SE3Space):
        sp = ob.SE3StateSpace()
        rv = space.parts[0]
        assert isinstance(rv, RealVectorSpace)
        sp.setBounds(_bounds(ob, rv.low, rv.high))

        def to_np(s):
            r = s.rotation()
            return np.array([s.getX(), s.getY(), s.getZ(), r.x, r.y, r.z, r.w])

        def set_state(s, x):
            s.setXYZ(*map(float, x[:3]))
            r = s.rotation()
            r.x, r.y, r.z, r.w = map(float, x[3:7])

        return sp, to_np, set_state
    if isinstance(space, SE2Space):
        sp = ob.SE2StateSpace()
        rv2 = space.parts[0]
        assert isinstance(rv2, RealVectorSpace)
        sp.setBounds(_bounds(ob, rv2.low, rv2.high))

        def to_np2(s):
            return np.array([s.getX(), s.getY(), s.getYaw()])

        def set2(s, x):
            s.setXY(float(x[0]), float(x[1]))
            s.setYaw(float(x[2]))

        return sp, to_np2, set2
    if isinstance(space, JointGroupSpace) and space.continuous.any():
        cs = ob.CompoundStateSpace()
        for j in range(space.dim):
            if space.continuous[j]:
                cs.addSubspace(ob.SO2StateSpace(), 1.0)
            else:
                rv = ob.RealVectorStateSpace(1)
                rv.setBounds(_bounds(ob, space.low[j : j + 1], space.high[j : j + 1]))
                cs.addSubspace(rv, 1.0)
        cont = space.continuous.copy()

        def to_npc(s):
            return np.array([s[j].value if cont[j] else s[j][0] for j in range(len(cont))])

        def setc(s, x):
            for j in range(len(cont)):
                if cont[j]:
                    s[j].value = float(x[j])
                else:
                    s[j][0] = float(x[j])

        cs.registerDefaultProjection(_projection(ob, cs, space, to_npc))
        return cs, to_npc, setc
    if isinstance(space, RealVectorSpace | JointGroupSpace):
        n = space.dim
        sp = ob.RealVectorStateSpace(n)
        sp.setBounds(_bounds(ob, space.low, space.high))

        def to_npv(s):
            return np.array([s[i] for i in range(n)])

        def setv(s, x):
            for i in range(n):
                s[i] = float(x[i])

        return sp, to_npv, setv
    raise InvalidArgument(f"no OMPL space for {type(space).__name__}")


def _projection(ob, cs, space: StateSpace, to_np):
    """passo's default projection of ``space`` as an OMPL ProjectionEvaluator (KPIECE)."""
    sizes = space.projection_cell_sizes()

    class _Projection(ob.ProjectionEvaluator):
        def getDimension(self) -> int:
            return len(sizes)

        def defaultCellSizes(self) -> None:
            for i, c in enumerate(sizes):
                self.setCellSizes(i, float(c))

        def project(self, state, out) -> None:
            for i, v in enumerate(space.project(to_np(state))):
                out[i] = float(v)

    return _Projection(cs)


_STATUS = {
    "Exact solution": PlannerStatus.EXACT,
    "Approximate solution": PlannerStatus.APPROXIMATE,
    "Invalid start": PlannerStatus.INVALID_START,
    "Invalid goal": PlannerStatus.INVALID_GOAL,
    "Infeasible": PlannerStatus.INFEASIBLE,
}


@contextlib.contextmanager
def _quiet_ompl() -> Iterator[None]:
    _, _, ou = _ompl()
    ou.setLogLevel(ou.LOG_NONE)
    yield


def solve_with_ompl(
    problem: MotionProblem,
    planner: str,
    time_limit: float,
    *,
    seed: int | None = None,
    is_valid_one: Callable[[np.ndarray], bool] | None = None,
) -> PlanResult:
    """Solve ``problem`` with OMPL's planner of that name; returns a passo :class:`PlanResult`.

    Args:
        is_valid_one: a one-state validity function; by default the problem's batch function
            is called on one state at a time.
    """
    names = {n.lower(): n for n in OMPL_PLANNERS}
    if planner.lower() not in names:
        raise UnknownName("OMPL planner", planner, OMPL_PLANNERS)
    name = names[planner.lower()]
    _ob, og, ou = _ompl()
    if seed is not None:
        ou.RNG.setSeed(int(seed) + 1)
    sp, to_np, set_state = ompl_space(problem.space)
    sp.setLongestValidSegmentFraction(problem.resolution)
    ss = og.SimpleSetup(sp)
    checks = [0]
    one = is_valid_one or (lambda x: bool(problem.is_valid(x[None])[0]))

    def valid(s) -> bool:
        checks[0] += 1
        return bool(one(to_np(s)))

    ss.setStateValidityChecker(valid)
    start, goal = sp.allocState(), sp.allocState()
    set_state(start, problem.start)
    set_state(goal, problem.goal)
    ss.setStartAndGoalStates(start, goal, float(problem.goal_tolerance or 1e-9))
    si = ss.getSpaceInformation()
    p = getattr(og, name)(si)
    ss.setPlanner(p)
    ss.setup()
    t0 = time.perf_counter()
    status = ss.solve(float(time_limit))
    elapsed = time.perf_counter() - t0
    text = status.asString() if hasattr(status, "asString") else str(status)
    st = _STATUS.get(text, PlannerStatus.TIMEOUT)
    path = None
    if st in (PlannerStatus.EXACT, PlannerStatus.APPROXIMATE) and ss.haveSolutionPath():
        pg = ss.getSolutionPath()
        path = np.stack([to_np(pg.getState(i)) for i in range(pg.getStateCount())])
        if st is PlannerStatus.APPROXIMATE and not problem.allow_approximate:
            st, path = PlannerStatus.TIMEOUT, None
    stats = PlannerStats(time_s=elapsed, state_checks=checks[0])
    length = problem.space.path_length(path) if path is not None else float("nan")
    return PlanResult(status=st, path=path, stats=stats, planner=f"ompl.{name}", length=length)
