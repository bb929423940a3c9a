"""The MuJoCo model of a robot in a world: free-floating base, joint servos, floor, obstacles.

Built in two steps (build apart from solve): :func:`build_spec` returns the editable
``mujoco.MjSpec`` and :func:`build_sim_model` compiles it into a :class:`SimModel` that also
says where each actuated joint lives in ``qpos``/``qvel``/``ctrl``.

Each actuated joint gets a MuJoCo ``general`` actuator set up as the thesis' PD servo,

    tau = clip(kp * ctrl - kp * q - kd * qd, -effort, effort),

so with ``ctrl = q_ref + (kd * qd_ref + tau_ff) / kp`` it applies
``kp (q_ref - q) + kd (qd_ref - qd) + tau_ff`` within the torque limit. Keeping the servo
inside MuJoCo (rather than writing ``qfrc_applied``) lets the ``implicitfast`` integrator treat
its damping implicitly, which is what makes stiff servos on light links stable at 1-2 ms.
Robot geoms collide with the world only (no self-collision, as Gazebo's default).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from passo.errors import FrameNotFound, SimulationError, TrajectoryError
from passo.kinematics.com import com, total_mass
from passo.simulation.params import SimulationParams
from passo.simulation.urdf_import import urdf_to_spec
from passo.simulation.world_geoms import ROBOT_CONAFFINITY, ROBOT_CONTYPE, add_world

SIDES = ("left", "right")


@dataclass
class SimModel:
    """A compiled MuJoCo model and the addresses passo needs in it.

    Attributes:
        model: the ``mujoco.MjModel``.
        joint_names: actuated joints, in the robot's order (= actuator order).
        qpos_adr, dof_adr: ``(n,)`` addresses of those joints in ``qpos`` and ``qvel``.
        kp, kd, effort: ``(n,)`` servo gains and torque limits.
        root_body: body id of the URDF root link (carries the free joint).
        foot_bodies: per side, body id of the foot link.
        sole_sites: per side, site id at the sole centre (on the sole's bottom face).
        robot_bodies: ``(nbody,) bool``, which bodies belong to the robot.
        mass: total robot mass [kg].
        world_info: what obstacles were added.
        effort_fallback: joints whose URDF gave no torque limit (they got the robot's largest).
        weight_torque_nm: ``M g h`` of the robot (:func:`weight_torque`) [N m].
    """

    model: mujoco.MjModel
    joint_names: list[str]
    qpos_adr: np.ndarray
    dof_adr: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    effort: np.ndarray
    root_body: int
    foot_bodies: dict[str, int]
    sole_sites: dict[str, int]
    robot_bodies: np.ndarray
    mass: float
    leg_dofs: dict[str, np.ndarray] = field(default_factory=dict)
    world_info: dict[str, Any] = field(default_factory=dict)
    effort_fallback: list[str] = field(default_factory=list)
    weight_torque_nm: float = 0.0

    def qpos_from(self, base_xyzquat: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """MuJoCo ``qpos`` from a base pose ``x, y, z, qx, qy, qz, qw`` and joint positions."""
        qpos = self.model.qpos0.copy()
        b = np.asarray(base_xyzquat, dtype=float)
        qpos[0:3] = b[0:3]
        quat = np.array([b[6], b[3], b[4], b[5]])  # xyzw -> wxyz
        qpos[3:7] = quat / np.linalg.norm(quat)
        qpos[self.qpos_adr] = joints
        return qpos


def _foot_link(robot: Any, spec: mujoco.MjSpec, frame: str) -> tuple[str, np.ndarray, np.ndarray]:
    """The MuJoCo body carrying pinocchio frame ``frame``, and the frame's pose in that body."""
    import pinocchio as pin

    names = {b.name for b in spec.bodies}
    model = robot.model
    if not model.existFrame(frame):
        raise FrameNotFound(frame, [f.name for f in model.frames], kind="foot frame")
    fid = model.getFrameId(frame)
    T = pin.SE3.Identity()
    while model.frames[fid].name not in names:
        f = model.frames[fid]
        if f.parentFrame == fid or fid == 0:
            raise SimulationError(f"foot frame {frame!r} is not attached to any URDF link MuJoCo knows")
        T = f.placement * T
        fid = f.parentFrame
    return model.frames[fid].name, T.translation.copy(), T.rotation.copy()


def weight_torque(robot: Any) -> float:
    """``M g h`` [N m]: the robot's total mass × g × its standing CoM height above the soles."""
    return total_mass(robot) * 9.81 * max(float(com(robot, robot.q_standing)[2]), 0.0)


CHAIN_LINK_MASS = 1e-5
"""Mass [kg] given to a massless link between two joints (inertia: the compiler's bound)."""


def bound_chain_links(spec: mujoco.MjSpec) -> list[str]:
    """Give the massless links that only carry other links a tiny mass; returns their names.

    URDFs model a joint of two or three axes (a hip, a shoulder) as a chain of one-axis joints
    through massless "virtual" links, which ROS tools and pinocchio accept; MuJoCo rejects a
    moving body without mass. Such a link (a joint, at least one child body) gets
    :data:`CHAIN_LINK_MASS`; the joint's armature keeps its axis well conditioned. A massless
    leaf link stays an error: nothing says what it should weigh.
    """
    bounded = []
    for b in spec.bodies:
        if b.name == "world" or b.mass > 0 or not list(b.joints) or not list(b.bodies):
            continue
        b.mass = CHAIN_LINK_MASS
        b.inertia = [1e-9, 1e-9, 1e-9]
        b.explicitinertial = True
        bounded.append(b.name)
    return bounded


def build_spec(robot: Any, world: Any = None, params: SimulationParams | None = None, *,
               region: np.ndarray | None = None,
               package_paths: tuple[str, ...] = ()) -> tuple[mujoco.MjSpec, dict[str, Any]]:
    """The editable MuJoCo spec of ``robot`` (a :class:`passo.robot.Robot`) standing in ``world``.

    Args:
        robot: has ``.urdf_path``, ``.model`` (pinocchio), ``.joint_names``, ``.effort_limit``,
            ``.humanoid.legs[side]`` with ``.foot_frame``, ``.T_foot_sole`` and ``.joints``.
        world: a :class:`passo.world.World` or ``None`` (floor only).
        params: simulation options.
        region: ``(2, 2)`` xy min/max of the walk; only obstacles there are added.
        package_paths: extra folders for ``package://`` URIs.

    Returns:
        The spec and a dict of names: ``{"free_joint", "actuators", "sole_sites", "world"}``.

    Raises:
        SimulationError: the robot is fixed to the world or lacks a joint the robot lists.
    """
    params = params or SimulationParams()
    # the folders passo's loader resolved package:// URIs with: an expanded xacro lives in the
    # temp folder, far from the packages its URIs name
    desc = getattr(robot, "description", None)
    package_roots = [str(p) for p in getattr(desc, "package_roots", ())]
    # the URDF as passo's loader normalized it (meshes found, materials named): the robot
    # MuJoCo builds is the one passo planned for
    spec = urdf_to_spec(robot.urdf_path, (*package_paths, *package_roots),
                        collada_up_axis=bool(getattr(robot, "collada_up_axis", False)),
                        text=getattr(desc, "urdf_xml", None) or None)
    bound_chain_links(spec)
    roots = list(spec.worldbody.bodies)
    if len(roots) != 1:
        raise SimulationError(
            f"the URDF {robot.urdf_path} has {len(roots)} root bodies in MuJoCo; a walking robot "
            "needs one root link (remove a fixed joint to a 'world' link)"
        )
    root = roots[0]
    if list(root.joints):
        raise SimulationError(f"the URDF root link {root.name!r} is jointed to the world; a walking robot needs a free base")
    root.add_freejoint(name="passo_root")
    spec.option.timestep = params.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.visual.global_.offwidth = max(640, int(params.image_size[0]))
    spec.visual.global_.offheight = max(480, int(params.image_size[1]))
    for g in spec.geoms:
        if g.contype or g.conaffinity:
            g.contype, g.conaffinity = ROBOT_CONTYPE, ROBOT_CONAFFINITY
            g.friction = list(params.friction)
            g.solref = list(params.solref)
            g.solimp = list(params.solimp)
    joints = {j.name: j for j in spec.joints}
    missing = [j for j in robot.joint_names if j not in joints]
    if missing:
        raise TrajectoryError(
            f"MuJoCo's model of {robot.urdf_path} lacks the robot's joint(s) {', '.join(missing)}; "
            "check that the URDF and the robot description match"
        )
    effort = np.asarray(robot.effort_limit, dtype=float)
    usable = np.isfinite(effort) & (effort > 0)
    fallback: list[str] = []
    if usable.any() and not usable.all():
        # URDFs often leave <limit effort> at 0 on joints nobody loads (head, wrists): give
        # those the strongest servo the robot has, and say so in the result.
        fallback = [j for j, ok in zip(robot.joint_names, usable, strict=True) if not ok]
        effort = np.where(usable, effort, effort[usable].max())
    actuators = []
    scale = params.gain_scale(weight_torque(robot))
    for name, urdf_effort in zip(robot.joint_names, effort, strict=True):
        kp, kd, lim = params.gains_for(name, float(urdf_effort), scale)
        j = joints[name]
        j.armature = params.armature
        j.damping = [params.joint_damping, 0.0, 0.0]
        a = spec.add_actuator(name=f"servo_{name}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        gain = np.zeros(10)
        gain[0] = kp
        bias = np.zeros(10)
        bias[1], bias[2] = -kp, -kd
        a.gainprm, a.biasprm = gain.tolist(), bias.tolist()
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.forcerange = [-lim, lim]
        actuators.append(a.name)
    sole_sites = {}
    bodies = {b.name: b for b in spec.bodies}
    for side in SIDES:
        leg = robot.humanoid.legs[side]
        link, p, R = _foot_link(robot, spec, leg.foot_frame)
        T = leg.T_foot_sole
        p_sole = R @ np.asarray(T.translation) + p
        R_sole = R @ np.asarray(T.rotation)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, R_sole.reshape(-1))
        site = bodies[link].add_site(name=f"passo_sole_{side}", pos=p_sole.tolist(), quat=quat.tolist(),
                                     size=[0.005, 0.005, 0.005], group=4)
        sole_sites[side] = site.name
    world_info = add_world(spec, world, params, region)
    return spec, {"free_joint": "passo_root", "actuators": actuators, "sole_sites": sole_sites,
                  "root": root.name, "world": world_info, "effort_fallback": fallback}


def compile_spec(spec: mujoco.MjSpec, what: str) -> mujoco.MjModel:
    """Compile, turning MuJoCo's complaint into a :class:`SimulationError` that says what to fix."""
    try:
        return spec.compile()
    except Exception as e:  # mujoco raises ValueError with the compiler's message
        msg = " ".join(str(e).split())
        hint = ""
        if "mass" in msg or "inertia" in msg:
            hint = "; give every moving link a positive <inertial> mass and inertia"
        raise SimulationError(f"MuJoCo cannot compile {what}: {msg}{hint or '; fix the URDF'}") from e


def build_sim_model(robot: Any, world: Any = None, params: SimulationParams | None = None, *,
                    region: np.ndarray | None = None, package_paths: tuple[str, ...] = ()) -> SimModel:
    """Compile the robot in the world (see :func:`build_spec`) into a :class:`SimModel`.

    Raises:
        SimulationError: MuJoCo rejects the robot (its message and a hint are kept).
    """
    spec, names = build_spec(robot, world, params, region=region, package_paths=package_paths)
    model = compile_spec(spec, f"the robot {robot.urdf_path}")
    jid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in robot.joint_names]
    aid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in names["actuators"]]
    if aid != list(range(len(aid))):
        raise SimulationError("internal: actuators are not in joint order")
    root_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, names["root"])
    robot_bodies = np.zeros(model.nbody, dtype=bool)
    for b in range(model.nbody):
        robot_bodies[b] = model.body_rootid[b] == root_body
    sole_sites = {s: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, n) for s, n in names["sole_sites"].items()}
    leg_dofs = {}
    for side in SIDES:
        leg_joints = [j for j in robot.humanoid.legs[side].joints if j in robot.joint_names]
        leg_dofs[side] = np.array([model.jnt_dofadr[jid[robot.joint_names.index(j)]] for j in leg_joints], dtype=int)
    return SimModel(
        model=model, joint_names=list(robot.joint_names),
        qpos_adr=np.array([model.jnt_qposadr[j] for j in jid], dtype=int),
        dof_adr=np.array([model.jnt_dofadr[j] for j in jid], dtype=int),
        kp=model.actuator_gainprm[:, 0].copy(), kd=-model.actuator_biasprm[:, 2].copy(),
        effort=model.actuator_forcerange[:, 1].copy(), root_body=root_body,
        foot_bodies={s: int(model.site_bodyid[i]) for s, i in sole_sites.items()},
        sole_sites=sole_sites, robot_bodies=robot_bodies,
        mass=float(model.body_subtreemass[root_body]), leg_dofs=leg_dofs, world_info=names["world"],
        effort_fallback=names["effort_fallback"], weight_torque_nm=weight_torque(robot),
    )
