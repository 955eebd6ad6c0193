"""The Mantis in MuJoCo: the same URDF, the same motor law and ground, another engine.

=====================  =====================================================================
in                     ``MotorPlan``: (T, 3N) joint targets (rad), (3N,) torque limits (N m)
out                    ``Rollout``: (W+1, 3) body centre of mass (m) at the window's start and
                       after each of its W control steps; with ``record=True`` also ``Traces``
model                  ``urdf/mantis.urdf`` through MuJoCo's own URDF import (``MjSpec``); added
                       here in code: a free joint under the body, the floor, one actuator per
                       joint; fixed joints kept as bodies (the feet), visual geometry dropped
physics                flat plane, gravity ``sim.gravity``, sliding friction ``sim.friction``
                       (condim 3: no torsional or rolling friction, as in PyBullet), robot geoms
                       collide with the floor only (PyBullet's self-collision is off too),
                       ``sim.mujoco.timestep``, ``integrator``, ``iterations``, ``cone``,
                       contact time constant ``contact_timeconst`` and damping ratio
                       ``contact_dampratio``
motors                 the Webots law as a joint servo: torque = kv (gain x error - velocity),
                       with kv = ``sim.mujoco.motor_damping`` large enough that the joint
                       velocity follows gain x error within a few milliseconds, clipped to the
                       plan's torque limits (``actuator_forcerange``), kv scaled with a joint's
                       limit over its rated torque (a locked leg's brake is stiffer, a limp
                       joint slack); ``implicitfast`` treats the kv term implicitly, which
                       keeps a stiff servo stable; ``sim.mujoco.armature`` of rotor inertia
=====================  =====================================================================

Why a copy of the settled ``MjData``: MuJoCo's state is its ``MjData``, and ``mj_copyData`` from
the settled standing state restores everything, the solver's warm start included, so the same
plan gives bit-identical results whatever was simulated before and in whichever process.

Webots also caps the commanded velocity at ``sim.max_velocity``. The servo here does not clip it:
the 5-degree-per-step rate limit keeps commands near 2.7 rad/s, and the commanded velocity,
gain x error, passes the cap only when a joint lags its target by more than 1 rad
(``docs/mujoco.md`` measures how rarely).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import MujocoCone, MujocoIntegrator, SimConfig
from hexapod_ga.sim.simulator import (
    EndCheck,
    MotorPlan,
    Rollout,
    Simulator,
    StopRule,
    TraceBuffer,
    check_substeps,
    ended_rollout,
)

BODY = "body"  # the URDF's root link
FLOOR = "floor"
DROP_HEIGHT = 2.0  # m, where the body is put before it is lowered onto its feet
FOOT_CLEARANCE = 0.002  # m, feet start this far above the ground
_INTEGRATORS = {
    MujocoIntegrator.euler: mujoco.mjtIntegrator.mjINT_EULER,
    MujocoIntegrator.implicitfast: mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    MujocoIntegrator.implicit: mujoco.mjtIntegrator.mjINT_IMPLICIT,
    MujocoIntegrator.rk4: mujoco.mjtIntegrator.mjINT_RK4,
}


# MuJoCo's warnings that it found a bad state (and reset the data to carry on).
_INSTABILITY_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
)


def _note_warning(message: str) -> None:
    """MuJoCo's warning handler: keep the message for the evaluation's detail, print nothing.

    Without it MuJoCo prints every warning (two per physics step once a state has gone bad) to
    the run's log; the evaluation that blew up gets one log line from the run loop instead.
    """
    global _last_warning
    _last_warning = message.strip()


_last_warning = ""
mujoco.set_mju_user_warning(_note_warning)

_CONES = {
    MujocoCone.pyramidal: mujoco.mjtCone.mjCONE_PYRAMIDAL,
    MujocoCone.elliptic: mujoco.mjtCone.mjCONE_ELLIPTIC,
}


def build_model(
    sim: SimConfig, mantis: robot.Mantis, urdf_path: Path | str | None = None
) -> mujoco.MjModel:
    """Compile the Mantis for MuJoCo from the URDF, with the floor and the motors added.

    Raises:
        FileNotFoundError: the URDF is missing.
    """
    urdf_path = Path(mantis.urdf_path if urdf_path is None else urdf_path)
    if not urdf_path.is_file():
        raise FileNotFoundError(f"robot model not found: {urdf_path} (expected a URDF file)")
    mj = sim.mujoco
    spec = mujoco.MjSpec.from_file(str(urdf_path))
    spec.compiler.fusestatic = False  # keep each foot a body of its own, as in the URDF
    spec.option.timestep = mj.timestep
    spec.option.integrator = _INTEGRATORS[MujocoIntegrator(mj.integrator)]
    spec.option.iterations = mj.iterations
    spec.option.cone = _CONES[MujocoCone(mj.cone)]
    spec.option.gravity = [0.0, 0.0, -sim.gravity]

    contact = dict(
        friction=[sim.friction, 0.0, 0.0],
        condim=3,
        solref=[mj.contact_timeconst, mj.contact_dampratio],
    )
    body = spec.body(BODY)
    body.add_freejoint(name="root")
    for geom in spec.geoms:  # the robot's collision geometry: against the floor only
        geom.contype, geom.conaffinity = 1, 0
        geom.friction, geom.condim, geom.solref = (
            contact["friction"],
            contact["condim"],
            contact["solref"],
        )
    spec.worldbody.add_geom(
        name=FLOOR,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 1.0],
        contype=0,
        conaffinity=1,
        **contact,
    )
    kv = mj.motor_damping
    for leg in range(mantis.legs):
        for joint in range(robot.N_JOINTS_PER_LEG):
            name = mantis.joint_name(leg, joint)
            spec.joint(name).armature = mj.armature
            spec.add_actuator(
                name=name,
                target=name,
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
                gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                gainprm=[kv * sim.motor_gain] + [0.0] * 9,
                biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                biasprm=[0.0, -kv * sim.motor_gain, -kv] + [0.0] * 7,
                forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE,
                forcerange=[-robot.JOINT_MAX_TORQUE[joint], robot.JOINT_MAX_TORQUE[joint]],
                ctrllimited=mujoco.mjtLimited.mjLIMITED_FALSE,
            )
    return spec.compile()


class MujocoSimulator(Simulator):
    """One MuJoCo model and data holding the Mantis on flat ground.

    Args:
        sim: physics settings (``sim.mujoco`` for MuJoCo's own).
        mantis: the robot.
        urdf_path: its model (``mantis.urdf_path`` by default).

    Raises:
        FileNotFoundError: the URDF is missing.
        ValueError: ``sim.mujoco.timestep`` does not divide the control step.
    """

    def __init__(
        self, sim: SimConfig, mantis: robot.Mantis, urdf_path: Path | str | None = None
    ) -> None:
        self.sim = sim
        self.mantis = mantis
        self.substeps = check_substeps("sim.mujoco.timestep", sim.mujoco.timestep, sim.control_step)
        self.model = build_model(sim, mantis, urdf_path)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.body = m.body(BODY).id
        # Actuators, joints' qpos/qvel addresses, in the project's joint order
        # (hexapod_ga.config.robot).
        names = [
            mantis.joint_name(leg, joint)
            for leg in range(mantis.legs)
            for joint in range(robot.N_JOINTS_PER_LEG)
        ]
        self.actuators = np.array([m.actuator(n).id for n in names])
        self.qpos = np.array([m.jnt_qposadr[m.joint(n).id] for n in names])
        self.qvel = np.array([m.jnt_dofadr[m.joint(n).id] for n in names])
        if not np.array_equal(self.actuators, np.arange(mantis.n_joints)):
            raise RuntimeError("MuJoCo actuators are not in the project's joint order")
        self.rated_torque = m.actuator_forcerange[:, 1].copy()
        # Links in URDF joint order, as PyBullet numbers them: every non-root body but the world.
        self.links = np.array([b for b in range(m.nbody) if b not in (0, self.body)])
        self.link_names: tuple[str, ...] = tuple(m.body(b).name for b in self.links)
        self.feet = np.array([m.body(f"{name}_foot_link").id for name in mantis.leg_names])
        # A body's index among the links (as contact checks name them); the root body is -1.
        self._link_of_body = {int(b): i for i, b in enumerate(self.links)}
        self._link_of_body[self.body] = -1
        self._foot_links = [self._link_of_body[int(f)] for f in self.feet]
        self.floor = m.geom(FLOOR).id
        self._foot_geoms = {
            int(g): leg
            for leg, foot in enumerate(self.feet)
            for g in np.flatnonzero(m.geom_bodyid == foot)
        }
        self._stand()
        self.state = mujoco.MjData(self.model)
        mujoco.mj_copyData(self.state, self.model, self.data)

    # -- set-up ---------------------------------------------------------------------------
    def _stand(self) -> None:
        """Put the robot in the standing pose with its feet on the ground, and let it settle."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        pose = self.mantis.standing_pose.reshape(-1)
        d.qpos[self.qpos] = pose
        d.qpos[0:3] = [0.0, 0.0, DROP_HEIGHT]
        mujoco.mj_kinematics(m, d)
        foot_radius = float(m.geom_size[next(iter(self._foot_geoms)), 0])
        lowest = float(d.xpos[self.feet, 2].min())
        d.qpos[2] = DROP_HEIGHT - (lowest - foot_radius - FOOT_CLEARANCE)
        mujoco.mj_forward(m, d)
        n_settle = int(round(self.sim.settle_time / self.sim.control_step))
        hold = np.tile(pose, (n_settle, 1))
        torque = np.tile(robot.JOINT_MAX_TORQUE, self.mantis.legs)
        self._play(MotorPlan(hold, torque, 0), False)

    # -- properties ----------------------------------------------------------------------
    def total_mass(self) -> float:
        """Sum of the masses of the body and every link (kg), as MuJoCo has them."""
        return float(self.model.body_mass.sum())

    def joint_world_positions(self, leg_joint: int = 0) -> np.ndarray:
        """(N, 3) world positions (m) of one joint of every leg (0 = coxa), in the current state."""
        mujoco.mj_kinematics(self.model, self.data)
        joints = [
            self.model.joint(self.mantis.joint_name(leg, leg_joint)).id
            for leg in range(self.mantis.legs)
        ]
        return self.data.xanchor[joints].copy()

    def set_joint_angles(self, angles: np.ndarray) -> None:
        """Pose the joints at (N, 3) angles (rad), at rest, in the current state (for checks)."""
        self.data.qpos[self.qpos] = np.asarray(angles).reshape(-1)
        self.data.qvel[self.qvel] = 0.0
        mujoco.mj_kinematics(self.model, self.data)

    def base_frame(self) -> tuple[np.ndarray, np.ndarray]:
        """Position of the body frame's origin (the coxa plane) and its orientation, now."""
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.xpos[self.body].copy(), _xyzw(self.data.xquat[self.body])

    # -- evaluation ----------------------------------------------------------------------
    def reset(self) -> None:
        """Back to the saved standing state."""
        mujoco.mj_copyData(self.data, self.model, self.state)

    def _touching(self) -> list[int]:
        """Indices (into ``self.links``, -1 for the body) of links touching the floor now."""
        d, n = self.data, self.data.ncon
        if n == 0:
            return []
        geoms = d.contact.geom[:n]
        touching = (d.contact.dist[:n] <= 0.0) & (geoms == self.floor).any(axis=1)
        other = np.where(geoms[:, 0] == self.floor, geoms[:, 1], geoms[:, 0])[touching]
        return [self._link_of_body[b] for b in self.model.geom_bodyid[other]]

    def _warnings(self) -> int:
        """How many times MuJoCo has warned of an unstable simulation in this data."""
        return sum(int(self.data.warning[w].number) for w in _INSTABILITY_WARNINGS)

    def _set_motors(self, max_torque: np.ndarray) -> None:
        """Torque limits of a plan; each servo's gains scale with its joint's limit.

        A locked leg's brake (``robot.LOCKED_TORQUE_FACTOR`` times the rated torque) is that
        much stiffer too, so that it holds its pose under load as PyBullet's brake does; a limp
        joint (limit 0) gets no torque at all.
        """
        m, kv, gain = self.model, self.sim.mujoco.motor_damping, self.sim.motor_gain
        scale = max_torque / self.rated_torque
        m.actuator_forcerange[:, 0] = -max_torque
        m.actuator_forcerange[:, 1] = max_torque
        m.actuator_gainprm[:, 0] = kv * gain * scale
        m.actuator_biasprm[:, 1] = -kv * gain * scale
        m.actuator_biasprm[:, 2] = -kv * scale

    def _play(self, plan: MotorPlan, record: bool, stop: StopRule | None = None) -> Rollout:
        m, d = self.model, self.data
        self._set_motors(plan.max_torque)
        n_window = len(plan.targets) - plan.settle_steps
        gps = np.empty((n_window + 1, 3))
        recorder = _Recorder(self, n_window) if record else None
        check = EndCheck(stop, self.sim.control_step, self.link_names, tuple(self._foot_links))
        ended, end = None, n_window
        warnings = self._warnings()
        step, substeps, body = mujoco.mj_step, self.substeps, self.body
        if plan.settle_steps == 0:
            mujoco.mj_kinematics(m, d)
            gps[0] = d.xipos[body]
        for k, target in enumerate(plan.targets):
            d.ctrl[:] = target
            step(m, d, substeps)
            w = k - plan.settle_steps  # the window step just done; -1 is the last settling step
            if w >= -1:
                # mj_step leaves the poses of the last step's start: bring them to its end.
                mujoco.mj_kinematics(m, d)
                gps[w + 1] = d.xipos[body]
                if w >= 0:
                    if recorder is not None:
                        recorder.sample(w, target)
                    # MuJoCo resets its state when it finds a bad acceleration and carries on:
                    # its warning counter is the only trace of that.
                    warned = ""
                    if self._warnings() > warnings:
                        warned = (
                            "MuJoCo reported an unstable simulation "
                            f"({self._warning_names()}: {_last_warning})"
                        )
                    ended = check.after_step(
                        w, gps, lambda: float(d.xmat[body, 8]), self._touching, warned
                    )
                    if ended is not None:
                        end = w + 1
                        break
        self._set_motors(self.rated_torque)
        return ended_rollout(gps, recorder, ended, end)

    def _warning_names(self) -> str:
        return ", ".join(
            mujoco.mjtWarning(w).name for w in _INSTABILITY_WARNINGS if self.data.warning[w].number
        )

    def close(self) -> None:
        """Nothing to free: MuJoCo's model and data are ordinary Python objects."""


def _xyzw(wxyz: np.ndarray) -> np.ndarray:
    """MuJoCo's (w, x, y, z) quaternion as (x, y, z, w), the convention of ``Traces``."""
    return np.asarray([wxyz[1], wxyz[2], wxyz[3], wxyz[0]])


class _Recorder(TraceBuffer):
    """Collects the traces of one rollout (only used when traces are asked for)."""

    def __init__(self, sim: MujocoSimulator, n: int) -> None:
        super().__init__(n, len(sim.links), sim.sim.control_step, sim.mantis.legs)
        self.sim = sim

    def sample(self, w: int, target: np.ndarray) -> None:
        sim, d = self.sim, self.sim.data
        self.commanded[w] = target
        self.measured[w] = d.qpos[sim.qpos]
        # The body's inertial frame has the link frame's orientation in the URDF (rpy 0), which
        # is what PyBullet reports as the base orientation; MuJoCo's own inertial frame is the
        # principal axes, so the link frame's quaternion is used.
        self.base_position[w] = d.xipos[sim.body]
        self.base_orientation[w] = _xyzw(d.xquat[sim.body])
        for i in range(d.ncon):
            contact = d.contact[i]
            for geom, other in ((contact.geom1, contact.geom2), (contact.geom2, contact.geom1)):
                leg = sim._foot_geoms.get(int(geom))
                if leg is not None and other == sim.floor and contact.dist <= 0.0:
                    self.foot_contact[w, leg] = True
        self.link_position[w] = d.xpos[sim.links]
        self.link_orientation[w] = d.xquat[sim.links][:, [1, 2, 3, 0]]
