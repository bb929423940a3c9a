"""The same kinodynamic problem through OMPL's own control planners (``ompl.control``).

The :class:`~passo.planning.control.problem.ControlProblem` becomes an OMPL control
``SimpleSetup``: the phase space a ``CompoundStateSpace`` of the position space (as
:func:`passo.planning.ompl_bridge.ompl_space` maps it) and a ``RealVectorStateSpace`` of the
velocities with the same weights; a ``RealVectorControlSpace`` with the same bounds; the same
propagation step and control durations; the propagator a Python callback into passo's own
propagator (one state at a time — OMPL's interface); the validity callback the problem's
(limits and collision); the goal a ``GoalSampleableRegion`` with passo's distance, threshold
and goal samples. KPIECE1 and PDST get passo's projection.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from passo.errors import InvalidArgument, UnknownName
from passo.planning.control.problem import ControlProblem
from passo.planning.control.result import ControlPlanResult
from passo.planning.result import PlannerStats, PlannerStatus

#: the control planners OMPL's Python package can make (its PDST and SST have no constructor
#: there: "no constructor defined")
OMPL_CONTROL_PLANNERS = ("RRT", "KPIECE1", "EST")

_STATUS = {
    "Exact solution": PlannerStatus.EXACT,
    "Approximate solution": PlannerStatus.APPROXIMATE,
    "Invalid start": PlannerStatus.INVALID_START,
    "Invalid goal": PlannerStatus.INVALID_GOAL,
    "Infeasible": PlannerStatus.INFEASIBLE,
}


def _phase_space(problem: ControlProblem) -> tuple[Any, Any, Any]:
    from ompl import base as ob

    from passo.planning.ompl_bridge import _bounds, _projection, ompl_space

    sp = problem.space
    pos, pos_np, pos_set = ompl_space(sp.positions)
    vel = ob.RealVectorStateSpace(sp.nv)
    vel.setBounds(_bounds(ob, sp.velocities.low, sp.velocities.high))
    cs = ob.CompoundStateSpace()
    cs.addSubspace(pos, float(sp.weights[0]))
    cs.addSubspace(vel, float(sp.weights[1]))
    nv = sp.nv

    def to_np(s: Any) -> np.ndarray:
        v = s[1]
        return np.concatenate([pos_np(s[0]), [v[i] for i in range(nv)]])

    def set_state(s: Any, x: np.ndarray) -> None:
        pos_set(s[0], x[: sp.nq])
        v = s[1]
        for i in range(nv):
            v[i] = float(x[sp.nq + i])

    cs.registerDefaultProjection(_projection(ob, cs, sp, to_np))
    return cs, to_np, set_state


def solve_with_ompl_control(problem: ControlProblem, planner: str, time_limit: float, *,
                            seed: int | None = None) -> ControlPlanResult:
    """Solve ``problem`` with OMPL's control planner of that name (OMPL's defaults)."""
    from ompl import base as ob
    from ompl import control as oc
    from ompl import util as ou

    names = {n.lower(): n for n in OMPL_CONTROL_PLANNERS}
    if planner.lower() not in names:
        raise UnknownName("OMPL control planner", planner, OMPL_CONTROL_PLANNERS)
    name = names[planner.lower()]
    if problem.goal.velocity is not None:
        raise InvalidArgument("the OMPL cross-check takes goal regions without a goal velocity")
    ou.setLogLevel(ou.LOG_NONE)
    if seed is not None:
        ou.RNG.setSeed(int(seed) + 1)
    cs, to_np, set_state = _phase_space(problem)
    cspace = oc.RealVectorControlSpace(cs, problem.control_space.dim)
    from passo.planning.ompl_bridge import _bounds

    cspace.setBounds(_bounds(ob, problem.control_space.low, problem.control_space.high))
    ss = oc.SimpleSetup(cspace)
    m = problem.control_space.dim
    dt = problem.dt
    prop = problem.propagator
    checks = [0]

    def propagate(start: Any, control: Any, duration: float, result: Any) -> None:
        u = np.array([control[i] for i in range(m)])
        y = prop.propagate_one(to_np(start), u, max(1, round(duration / dt)))
        set_state(result, y)

    def valid(s: Any) -> bool:
        checks[0] += 1
        return bool(problem.states_valid(to_np(s)[None])[0])

    ss.setStatePropagator(propagate)
    ss.setStateValidityChecker(valid)
    si = ss.getSpaceInformation()
    si.setPropagationStepSize(dt)
    si.setMinMaxControlDuration(problem.min_steps, problem.max_steps)
    start = cs.allocState()
    set_state(start, problem.start)
    ss.setStartState(start)
    goal = problem.goal
    rng = np.random.default_rng(seed)

    class _Goal(ob.GoalSampleableRegion):
        def __init__(self, si_: Any) -> None:
            super().__init__(si_)
            self.setThreshold(goal.position_tolerance)

        def distanceGoal(self, s: Any) -> float:
            return float(goal.distance(to_np(s))[0])

        def sampleGoal(self, s: Any) -> None:
            set_state(s, goal.sample(rng, 1)[0])

        def maxSampleCount(self) -> int:
            return 1 << 30

    g = _Goal(si)
    ss.setGoal(g)
    p = getattr(oc, name)(si)
    ss.setPlanner(p)
    ss.setup()
    calls0 = prop.calls
    t0 = time.perf_counter()
    status = ss.solve(float(time_limit))
    elapsed = time.perf_counter() - t0
    st = _STATUS.get(status.asString(), PlannerStatus.TIMEOUT)
    states = controls = durations = None
    if st is PlannerStatus.EXACT and ss.haveSolutionPath():
        path = ss.getSolutionPath()
        states = np.stack([to_np(path.getState(i)) for i in range(path.getStateCount())])
        controls = np.array([[path.getControl(i)[j] for j in range(m)]
                             for i in range(path.getControlCount())])
        durations = np.array([round(path.getControlDuration(i) / dt)
                              for i in range(path.getControlCount())], int)
    elif st is PlannerStatus.APPROXIMATE:
        st = PlannerStatus.TIMEOUT
    stats = PlannerStats(time_s=elapsed, state_checks=checks[0],
                         validity_calls=prop.calls - calls0)
    return ControlPlanResult(st, states, controls, durations, dt, stats, f"ompl.{name}")
