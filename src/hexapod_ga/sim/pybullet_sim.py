"""The Mantis in PyBullet: one DIRECT client, loaded once, every evaluation from one saved state.

=====================  =====================================================================
in                     ``MotorPlan``: (T, 3N) joint targets (rad), (3N,) torque limits (N m)
out                    ``Rollout``: (W+1, 3) body centre of mass (m) at the window's start and
                       after each of its W control steps; with ``record=True`` also ``Traces``
physics               flat plane, gravity ``sim.gravity``, lateral friction ``sim.friction`` on
                       feet and ground, ``sim.physics_step`` seconds per physics step,
                       ``sim.solver_iterations``, self-collision off
motors                 PyBullet position control with positionGain = ``motor_gain`` * dt and
                       velocityGain = 1, which makes the commanded joint velocity
                       ``motor_gain`` * error (Webots' P-gain 10), capped at ``max_velocity``
                       and at the URDF's effort limits
=====================  =====================================================================

Why one saved state: ``restoreState`` takes microseconds, a new client and ``loadURDF`` about
15 ms; and with the engine parameter ``deterministicOverlappingPairs=1`` every replay from the
saved state is bit-identical, whatever was simulated before (bullet3 issues #2982, #4387, #4722),
so results do not depend on how evaluations are spread over worker processes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import SimConfig
from hexapod_ga.sim._quiet import import_pybullet
from hexapod_ga.sim.simulator import (
    EndCheck,
    MotorPlan,
    Rollout,
    Simulator,
    StopRule,
    TraceBuffer,
    check_substeps,
    ended_rollout,
    up_axis_z,
)

p = import_pybullet()
import pybullet_data  # noqa: E402  (after pybullet, whose banner import_pybullet silences)


class PyBulletSimulator(Simulator):
    """One PyBullet physics client holding the Mantis on flat ground.

    Args:
        sim: physics settings.
        mantis: the robot.
        urdf_path: its model (``mantis.urdf_path`` by default).

    Raises:
        FileNotFoundError: the URDF is missing.
    """

    def __init__(
        self, sim: SimConfig, mantis: robot.Mantis, urdf_path: Path | str | None = None
    ) -> None:
        urdf_path = Path(mantis.urdf_path if urdf_path is None else urdf_path)
        self.mantis = mantis
        if not urdf_path.is_file():
            raise FileNotFoundError(f"robot model not found: {urdf_path} (expected a URDF file)")
        self.sim = sim
        self.substeps = check_substeps("sim.physics_step", sim.physics_step, sim.control_step)
        self.client = p.connect(p.DIRECT)
        cid = self.client
        p.resetSimulation(physicsClientId=cid)
        p.setGravity(0, 0, -sim.gravity, physicsClientId=cid)
        p.setPhysicsEngineParameter(
            fixedTimeStep=sim.physics_step,
            numSolverIterations=sim.solver_iterations,
            deterministicOverlappingPairs=1,
            physicsClientId=cid,
        )
        self.plane = p.loadURDF(
            str(Path(pybullet_data.getDataPath()) / "plane.urdf"), physicsClientId=cid
        )
        self.robot = p.loadURDF(
            str(urdf_path), basePosition=[0, 0, 2.0], useFixedBase=False, physicsClientId=cid
        )
        self._index_joints()
        p.changeDynamics(self.plane, -1, lateralFriction=sim.friction, physicsClientId=cid)
        for link in range(-1, p.getNumJoints(self.robot, physicsClientId=cid)):
            p.changeDynamics(
                self.robot,
                link,
                lateralFriction=sim.friction,
                linearDamping=0.0,
                angularDamping=0.0,
                jointDamping=0.0,
                maxJointVelocity=sim.max_velocity,
                physicsClientId=cid,
            )
        # Turn off the default velocity motors so that only our position motors act.
        p.setJointMotorControlArray(
            self.robot,
            self.joint_ids,
            p.VELOCITY_CONTROL,
            forces=[0.0] * mantis.n_joints,
            physicsClientId=cid,
        )
        self._position_gains = [sim.motor_gain * sim.physics_step] * mantis.n_joints
        self._velocity_gains = [1.0] * mantis.n_joints
        self._stand()
        self.state = p.saveState(physicsClientId=cid)

    # -- set-up ---------------------------------------------------------------------------
    def _index_joints(self) -> None:
        cid = self.client
        by_name: dict[str, int] = {}
        link_names = []
        for j in range(p.getNumJoints(self.robot, physicsClientId=cid)):
            info = p.getJointInfo(self.robot, j, physicsClientId=cid)
            by_name[info[1].decode()] = j
            link_names.append(info[12].decode())
        self.joint_ids = [
            by_name[self.mantis.joint_name(leg, joint)]
            for leg in range(self.mantis.legs)
            for joint in range(robot.N_JOINTS_PER_LEG)
        ]
        self.foot_links = [by_name[f"{name}_foot"] for name in self.mantis.leg_names]
        self.link_names: tuple[str, ...] = tuple(link_names)

    def _stand(self) -> None:
        """Put the robot in the standing pose with its feet on the ground, and let it settle."""
        cid = self.client
        pose = self.mantis.standing_pose.reshape(-1)
        for j, q in zip(self.joint_ids, pose, strict=True):
            p.resetJointState(self.robot, j, float(q), 0.0, physicsClientId=cid)
        p.resetBasePositionAndOrientation(
            self.robot, [0, 0, 2.0], [0, 0, 0, 1], physicsClientId=cid
        )
        lowest = min(
            p.getLinkState(self.robot, f, computeForwardKinematics=1, physicsClientId=cid)[0][2]
            for f in self.foot_links
        )
        drop = lowest - 0.15 - 0.002  # feet 2 mm above the ground
        p.resetBasePositionAndOrientation(
            self.robot, [0, 0, 2.0 - drop], [0, 0, 0, 1], physicsClientId=cid
        )
        n_settle = int(round(self.sim.settle_time / self.sim.control_step))
        hold = np.tile(pose, (n_settle, 1))
        torque = np.tile(robot.JOINT_MAX_TORQUE, self.mantis.legs)
        self._play(MotorPlan(hold, torque, 0), False)

    # -- properties ----------------------------------------------------------------------
    def total_mass(self) -> float:
        """Sum of the masses of the base and every link (kg), as PyBullet has them."""
        cid = self.client
        return sum(
            p.getDynamicsInfo(self.robot, link, physicsClientId=cid)[0]
            for link in range(-1, p.getNumJoints(self.robot, physicsClientId=cid))
        )

    def joint_world_positions(self, leg_joint: int = 0) -> np.ndarray:
        """(N, 3) world positions (m) of one joint of every leg (0 = coxa), in the current state.

        A joint sits at the origin of its child link's frame.
        """
        cid = self.client
        joints = self.joint_ids[leg_joint :: robot.N_JOINTS_PER_LEG]
        states = p.getLinkStates(
            self.robot, joints, computeForwardKinematics=1, physicsClientId=cid
        )
        return np.asarray([s[4] for s in states])

    def set_joint_angles(self, angles: np.ndarray) -> None:
        """Pose the joints at (N, 3) angles (rad), at rest, in the current state (for checks)."""
        for j, q in zip(self.joint_ids, np.asarray(angles).reshape(-1), strict=True):
            p.resetJointState(self.robot, j, float(q), 0.0, physicsClientId=self.client)

    def base_frame(self) -> tuple[np.ndarray, np.ndarray]:
        """Position of the body frame's origin (the coxa plane) and its orientation, now."""
        cid = self.client
        com, orn = p.getBasePositionAndOrientation(self.robot, physicsClientId=cid)
        inertial = p.getDynamicsInfo(self.robot, -1, physicsClientId=cid)[3]
        rot = np.asarray(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return np.asarray(com) - rot @ np.asarray(inertial), np.asarray(orn)

    # -- evaluation ----------------------------------------------------------------------
    def reset(self) -> None:
        """Back to the saved standing state."""
        p.restoreState(stateId=self.state, physicsClientId=self.client)

    def _touching(self) -> list[int]:
        """Link indices of the robot in contact with the ground now (-1: the body)."""
        points = p.getContactPoints(self.robot, self.plane, physicsClientId=self.client)
        return [point[3] for point in points]

    def _play(self, plan: MotorPlan, record: bool, stop: StopRule | None = None) -> Rollout:
        cid, body = self.client, self.robot
        targets = plan.targets.tolist()  # lists are cheaper to hand to PyBullet than arrays
        forces = plan.max_torque.tolist()
        joints, kp, kd = self.joint_ids, self._position_gains, self._velocity_gains
        n_window = len(targets) - plan.settle_steps
        gps = np.empty((n_window + 1, 3))
        set_motors, step = p.setJointMotorControlArray, p.stepSimulation
        get_base, mode, substeps = (
            p.getBasePositionAndOrientation,
            p.POSITION_CONTROL,
            self.substeps,
        )
        recorder = _Recorder(self, n_window) if record else None
        check = EndCheck(stop, self.sim.control_step, self.link_names, tuple(self.foot_links))
        ended, end = None, n_window
        if plan.settle_steps == 0:
            gps[0] = get_base(body, physicsClientId=cid)[0]
        for k, target in enumerate(targets):
            set_motors(
                body,
                joints,
                mode,
                targetPositions=target,
                forces=forces,
                positionGains=kp,
                velocityGains=kd,
                physicsClientId=cid,
            )
            for _ in range(substeps):
                step(physicsClientId=cid)
            w = k - plan.settle_steps  # the window step just done; -1 is the last settling step
            if w >= -1:
                position, orientation = get_base(body, physicsClientId=cid)
                gps[w + 1] = position
                if w >= 0:
                    if recorder is not None:
                        recorder.sample(w, target)
                    ended = check.after_step(
                        w, gps, lambda o=orientation: up_axis_z(o), self._touching
                    )
                    if ended is not None:
                        end = w + 1
                        break
        return ended_rollout(gps, recorder, ended, end)

    def close(self) -> None:
        if p.isConnected(self.client):
            p.disconnect(self.client)


class _Recorder(TraceBuffer):
    """Collects the traces of one rollout (only used when traces are asked for)."""

    def __init__(self, sim: Simulator, n: int) -> None:
        super().__init__(n, len(sim.link_names), sim.sim.control_step, sim.mantis.legs)
        self.sim = sim

    def sample(self, w: int, target: list[float]) -> None:
        sim, cid, body = self.sim, self.sim.client, self.sim.robot
        self.commanded[w] = target
        states = p.getJointStates(body, sim.joint_ids, physicsClientId=cid)
        self.measured[w] = [s[0] for s in states]
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=cid)
        self.base_position[w], self.base_orientation[w] = pos, orn
        for leg, foot in enumerate(sim.foot_links):
            self.foot_contact[w, leg] = bool(
                p.getContactPoints(body, sim.plane, linkIndexA=foot, physicsClientId=cid)
            )
        # computeForwardKinematics: without it PyBullet returns the poses of one physics step ago
        links = p.getLinkStates(
            body,
            list(range(len(sim.link_names))),
            computeForwardKinematics=1,
            physicsClientId=cid,
        )
        for i, ls in enumerate(links):
            self.link_position[w, i] = ls[4]
            self.link_orientation[w, i] = ls[5]
