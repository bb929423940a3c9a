"""MuJoCo as the state propagator: a limb model stepped at its own time step.

One propagation step of ``dt`` is ``substeps = dt / timestep`` MuJoCo steps (``mj_step``, the
model's integrator). With torque control a batch of states goes through MuJoCo's
multi-threaded ``mujoco.rollout`` (one C call for every row and every step, the controls
held); every MuJoCo step's state comes back, so limits are checked at every step.
Acceleration control runs MuJoCo's inverse dynamics at each step (``mj_inverse``:
``tau = M(q) u + c(q, v)``, then ``mj_step`` with that torque); a step that needs more torque
than a motor has leaves the row NaN from there (not reachable: the bounds check rejects it).
"""

from __future__ import annotations

import mujoco
import numpy as np
from mujoco import rollout

from passo.errors import InvalidArgument
from passo.planning.control.control_space import RealVectorControlSpace, check_control_type
from passo.planning.control.mujoco_limb import LimbModel
from passo.planning.control.phase_space import PhaseSpace
from passo.planning.control.propagator import StatePropagator

_FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


class MuJoCoPropagator(StatePropagator):
    """Propagate limb states ``[q, v]`` (group order) in a :class:`LimbModel`.

    Args:
        limb: the limb model; space: its :class:`PhaseSpace`; control_space: torques or
            accelerations (``kind``), one per group joint.
        dt: propagation step [s], a whole number of MuJoCo steps.
        threads: MuJoCo data for rollout's thread pool (default 1: one core; 2 on an idle
            two-core machine).

    Attributes:
        substeps: MuJoCo steps per propagation step.
        fine: ``(N, steps · substeps, dim)`` every MuJoCo step of the last propagation.
    """

    def __init__(self, limb: LimbModel, space: PhaseSpace, control_space: RealVectorControlSpace,
                 dt: float, *, threads: int = 1) -> None:
        super().__init__(space, control_space, dt)
        self.limb = limb
        self.model = limb.model
        self.kind = check_control_type(control_space.kind)
        if self.kind == "velocity":
            raise InvalidArgument("MuJoCo's limb propagator takes torque or acceleration controls, "
                                  "not velocity commands")
        h = float(self.model.opt.timestep)
        n = self.dt / h
        if abs(n - round(n)) > 1e-6 or round(n) < 1:
            raise InvalidArgument(f"propagation step {self.dt} s must be a whole number of MuJoCo "
                                  f"steps ({h} s)")
        self.substeps = round(n)
        k = len(limb.joint_names)
        if space.nq != k or control_space.dim != k:
            raise InvalidArgument(f"the limb has {k} joints: the space and controls need {k} each")
        self.datas = [mujoco.MjData(self.model) for _ in range(max(1, int(threads)))]
        self.nstate = mujoco.mj_stateSize(self.model, _FULL)
        probe = mujoco.MjData(self.model)
        probe.qpos[:] = np.arange(self.model.nq) + 1.0
        probe.qvel[:] = -(np.arange(self.model.nv) + 1.0)
        buf = np.empty(self.nstate)
        mujoco.mj_getState(self.model, probe, buf, _FULL)
        self._template = np.zeros(self.nstate)
        # where q and v of the group live in MuJoCo's state vector
        self._iq = np.array([int(np.flatnonzero(buf == a + 1.0)[0]) for a in limb.qpos_adr])
        self._iv = np.array([int(np.flatnonzero(buf == -(a + 1.0))[0]) for a in limb.dof_adr])
        mujoco.mj_getState(self.model, mujoco.MjData(self.model), self._template, _FULL)
        self.fine: np.ndarray | None = None
        self._ctrl_index = np.arange(k)  # motors in group order

    def to_mujoco(self, x: np.ndarray) -> np.ndarray:
        """MuJoCo full-physics states ``(N, nstate)`` of limb states ``(N, 2k)``."""
        x = np.atleast_2d(x)
        s = np.repeat(self._template[None], len(x), axis=0)
        s[:, self._iq] = self.space.q(x)
        s[:, self._iv] = self.space.v(x)
        return s

    def from_mujoco(self, s: np.ndarray) -> np.ndarray:
        """Limb states of MuJoCo states ``(..., nstate)``."""
        return np.concatenate([s[..., self._iq], s[..., self._iv]], axis=-1)

    def _propagate(self, x0: np.ndarray, u: np.ndarray, steps: int) -> np.ndarray:
        n = steps * self.substeps
        if self.kind == "torque":
            ctrl = np.broadcast_to(u[:, None, :], (len(x0), n, u.shape[1]))
            state, _ = rollout.rollout(self.model, self.datas, self.to_mujoco(x0),
                                       np.ascontiguousarray(ctrl), nstep=n)
            fine = self.from_mujoco(state)
        else:
            fine = self._computed_torque(x0, u, n)
        self.space.wrap(fine)
        self.fine = fine
        return fine[:, self.substeps - 1 :: self.substeps]

    def _computed_torque(self, x0: np.ndarray, u: np.ndarray, n: int) -> np.ndarray:
        m, d = self.model, self.datas[0]
        lim = self.limb.torque_limit
        out = np.full((len(x0), n, self.space.dim), np.nan)
        iq, iv = self.limb.qpos_adr, self.limb.dof_adr
        for r in range(len(x0)):
            mujoco.mj_resetData(m, d)
            d.qpos[iq] = self.space.q(x0[r])
            d.qvel[iv] = self.space.v(x0[r])
            for k in range(n):
                d.qacc[:] = 0.0
                d.qacc[iv] = u[r]
                mujoco.mj_inverse(m, d)
                tau = d.qfrc_inverse[iv]
                if np.any(np.abs(tau) > lim):
                    break
                d.ctrl[self._ctrl_index] = tau
                mujoco.mj_step(m, d)
                out[r, k, : self.space.nq] = d.qpos[iq]
                out[r, k, self.space.nq :] = d.qvel[iv]
        return out

    def step_mujoco(self, x0: np.ndarray, u: np.ndarray, steps: int) -> np.ndarray:
        """The same propagation by plain ``mj_step`` calls on one ``MjData`` (the reference
        :meth:`propagate` is checked against; what a replay does), ``(steps, dim)``."""
        if self.kind != "torque":
            return self.propagate(x0, u, steps)[0]
        m = self.model
        d = mujoco.MjData(m)
        mujoco.mj_setState(m, d, self.to_mujoco(x0)[0], _FULL)
        d.ctrl[self._ctrl_index] = u
        out = []
        for _ in range(steps * self.substeps):
            mujoco.mj_step(m, d)
            buf = np.empty(self.nstate)
            mujoco.mj_getState(m, d, buf, _FULL)
            out.append(self.from_mujoco(buf))
        fine = self.space.wrap(np.array(out))
        return fine[self.substeps - 1 :: self.substeps]
