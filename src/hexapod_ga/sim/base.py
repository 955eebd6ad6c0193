"""The simulator interface: what every physics engine of the Mantis gives the rest of the code.

The controller, the fitness, the ablation modes, the strategies and the logs know only this
module. An engine takes a ``MotorPlan`` (joint targets for the settling steps and the window, and
torque limits) and returns a ``Rollout`` (the body's GPS trace, and on request the ``Traces`` a
replay draws). Engines: ``hexapod_ga.sim.pybullet_sim`` (the reference) and
``hexapod_ga.sim.mujoco_sim``; ``hexapod_ga.sim.open_simulator`` picks one by ``sim.engine``.

Every engine keeps the same contract:

=====================  =====================================================================
model                  ``urdf/mantis.urdf`` on a flat plane, lateral friction ``sim.friction``
motors                 the Webots law: joint velocity = ``sim.motor_gain`` x error, capped at
                       ``sim.max_velocity`` and at the torque limits of the plan
standing state         the standing pose settled for ``sim.settle_time``, kept once and
                       restored before every evaluation
determinism            the same plan gives bit-identical results, whatever ran before
=====================  =====================================================================
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from hexapod_ga import robot
from hexapod_ga.controller import MotorPlan


@dataclass(frozen=True)
class Traces:
    """Per control step of the window (W steps), for replays and recordings.

    Attributes:
        time: (W,) seconds since the window started, at the end of each step.
        commanded: (W, 6, 3) commanded joint angles (rad).
        measured: (W, 6, 3) measured joint angles (rad) at the end of each step.
        base_position: (W, 3) body centre of mass (m).
        base_orientation: (W, 4) body orientation, quaternion (x, y, z, w).
        foot_contact: (W, 6) whether each foot touches the ground.
        link_position: (W, L, 3) world position of every link frame (m), links in
            ``Simulator.link_names`` order.
        link_orientation: (W, L, 4) world orientation of every link frame (x, y, z, w).
    """

    time: np.ndarray
    commanded: np.ndarray
    measured: np.ndarray
    base_position: np.ndarray
    base_orientation: np.ndarray
    foot_contact: np.ndarray
    link_position: np.ndarray
    link_orientation: np.ndarray


class Ending(StrEnum):
    """Why an evaluation ended. Logged per evaluation (``evaluations.parquet``'s ``ended``)."""

    window = "window"  # the whole window was simulated
    tilt = "tilt"  # fell: the body's up axis tilted past the limit (StopRule.tilt_limit_deg)
    contact = "contact"  # fell: a link other than a foot touched the ground
    flight = "flight"  # all six feet off the ground for longer than the limit
    unstable = "unstable"  # the simulation blew up: the evaluation is failed, not scored

    @property
    def fell(self) -> bool:
        return self in (Ending.tilt, Ending.contact, Ending.flight)

    @property
    def code(self) -> int:
        """A small integer for binary logs (the journal): the member's position."""
        return _ENDING_ORDER.index(self)

    @classmethod
    def from_code(cls, code: int) -> Ending:
        return _ENDING_ORDER[int(code)]


_ENDING_ORDER = tuple(Ending)


@dataclass(frozen=True)
class StopRule:
    """When an engine stops an evaluation early, checked at the end of every window step.

    The engine always stops a simulation that blows up (``Ending.unstable``). With a rule it
    also stops at the first fall.

    Attributes:
        tilt_limit_deg: a fall when the body's up axis is further than this from the vertical.
        body_contact: a fall when any link other than a foot touches the ground.
        max_flight_steps: a fall after more than this many consecutive control steps with no
            foot on the ground; None: no limit.
    """

    tilt_limit_deg: float = 90.0
    body_contact: bool = True
    max_flight_steps: int | None = None


@dataclass(frozen=True)
class Rollout:
    """What one evaluation returns.

    Attributes:
        gps: (S+1, 3) body centre of mass (m): row 0 at the window's start, row k after step k,
            for the S = ``end_step`` window steps that were simulated (all W of them unless the
            evaluation stopped early).
        traces: the full per-step record (S steps), only when asked for.
        ending: why the evaluation ended.
        end_step: window steps simulated (the step at whose end the evaluation stopped).
        detail: what ended it, for people: the tilt, the link that touched the ground, or what
            blew up; empty when the whole window ran.
    """

    gps: np.ndarray
    traces: Traces | None = None
    ending: Ending = Ending.window
    end_step: int = -1
    detail: str = ""


class Simulator(ABC):
    """One engine holding the Mantis on flat ground, in its settled standing state.

    Attributes:
        link_names: names of the robot's links in the order of ``Traces.link_position``.
    """

    link_names: tuple[str, ...]

    @abstractmethod
    def run(self, plan: MotorPlan, record: bool = False) -> Rollout:
        """Play a motor plan from the standing state.

        Args:
            plan: targets for settling + window steps and torque limits.
            record: also return the per-step traces.

        Returns:
            The GPS trace of the window, and the traces if asked for.
        """

    @abstractmethod
    def reset(self) -> None:
        """Back to the saved standing state."""

    @abstractmethod
    def total_mass(self) -> float:
        """Sum of the masses of the body and every link (kg), as the engine has them."""

    @abstractmethod
    def joint_world_positions(self, leg_joint: int = 0) -> np.ndarray:
        """(6, 3) world positions (m) of one joint of every leg (0 = coxa), in the current state."""

    @abstractmethod
    def set_joint_angles(self, angles: np.ndarray) -> None:
        """Pose the joints at (6, 3) angles (rad), at rest, in the current state (for checks)."""

    @abstractmethod
    def base_frame(self) -> tuple[np.ndarray, np.ndarray]:
        """Position of the body frame's origin (the coxa plane) and its orientation (x, y, z, w)."""

    @abstractmethod
    def close(self) -> None:
        """Free the engine's resources."""

    def __enter__(self) -> Simulator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def check_substeps(key: str, physics_step: float, control_step: float) -> int:
    """Physics steps per control step; raise ValueError if ``physics_step`` does not divide it."""
    substeps = control_step / physics_step
    if abs(substeps - round(substeps)) > 1e-9 or round(substeps) < 1:
        raise ValueError(
            f"{key}={physics_step} must divide sim.control_step={control_step} into a whole "
            "number of steps"
        )
    return int(round(substeps))


class TraceBuffer:
    """The arrays of one rollout's ``Traces``, filled step by step by an engine's recorder."""

    def __init__(self, n: int, n_links: int, control_step: float) -> None:
        self.control_step = control_step
        self.commanded = np.empty((n, robot.N_JOINTS))
        self.measured = np.empty((n, robot.N_JOINTS))
        self.base_position = np.empty((n, 3))
        self.base_orientation = np.empty((n, 4))
        self.foot_contact = np.zeros((n, robot.N_LEGS), dtype=bool)
        self.link_position = np.empty((n, n_links, 3))
        self.link_orientation = np.empty((n, n_links, 4))

    def finish(self) -> Traces:
        n = self.commanded.shape[0]
        shape = (n, robot.N_LEGS, robot.N_JOINTS_PER_LEG)
        return Traces(
            time=(np.arange(n) + 1) * self.control_step,
            commanded=self.commanded.reshape(shape),
            measured=self.measured.reshape(shape),
            base_position=self.base_position,
            base_orientation=self.base_orientation,
            foot_contact=self.foot_contact,
            link_position=self.link_position,
            link_orientation=self.link_orientation,
        )
