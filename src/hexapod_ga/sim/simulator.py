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

import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import whole_steps


@dataclass(frozen=True)
class MotorPlan:
    """What the motors are told for one evaluation.

    Attributes:
        targets: (settle_steps + window_steps, 3N) commanded joint angles (rad), joint order
            ``leg * 3 + joint`` (see ``hexapod_ga.config.robot``).
        max_torque: (3N,) motor torque limits (N m; N legs, 18 on six); 0 for the joints of a
            limp leg.
        settle_steps: how many of the first rows belong to the settling period.
    """

    targets: np.ndarray
    max_torque: np.ndarray
    settle_steps: int


@dataclass(frozen=True)
class Traces:
    """Per control step of the window (W steps), for replays and recordings.

    Attributes:
        time: (W,) seconds since the window started, at the end of each step.
        commanded: (W, N, 3) commanded joint angles (rad).
        measured: (W, N, 3) measured joint angles (rad) at the end of each step.
        base_position: (W, 3) body centre of mass (m).
        base_orientation: (W, 4) body orientation, quaternion (x, y, z, w).
        foot_contact: (W, N) whether each foot touches the ground.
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
    flight = "flight"  # every foot off the ground for longer than the limit
    unstable = "unstable"  # the simulation blew up: the evaluation is failed, not scored

    @property
    def fell(self) -> bool:
        return self in (Ending.tilt, Ending.contact, Ending.flight)

    @property
    def code(self) -> int:
        """The member's number in binary logs (the journal): :data:`ENDING_CODES`."""
        return ENDING_CODES[self]

    @classmethod
    def from_code(cls, code: int) -> Ending:
        return _ENDING_OF_CODE[int(code)]


# The journal stores an ending as this number: fixed here, never a member's position, so that a
# new member changes no journal written before it.
ENDING_CODES: dict[Ending, int] = {
    Ending.window: 0,
    Ending.tilt: 1,
    Ending.contact: 2,
    Ending.flight: 3,
    Ending.unstable: 4,
}
_ENDING_OF_CODE = {code: ending for ending, code in ENDING_CODES.items()}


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
        mantis: the robot (``hexapod_ga.config.robot.Mantis``): its legs, names and poses.
        link_names: names of the robot's links in the order of ``Traces.link_position``.
    """

    mantis: robot.Mantis
    link_names: tuple[str, ...]

    def run(self, plan: MotorPlan, record: bool = False, stop: StopRule | None = None) -> Rollout:
        """Play a motor plan from the standing state.

        Args:
            plan: targets for settling + window steps and torque limits.
            record: also return the per-step traces (costs the engine extra queries).
            stop: end the evaluation at the first fall (None: only a blow-up ends it early).

        Returns:
            The GPS trace of the window up to where it ended, why it ended, and the traces if
            asked for.
        """
        self.reset()
        return self._play(plan, record, stop)

    @abstractmethod
    def _play(self, plan: MotorPlan, record: bool, stop: StopRule | None = None) -> Rollout:
        """Play a motor plan from the current state (:meth:`run` resets first)."""

    @abstractmethod
    def reset(self) -> None:
        """Back to the saved standing state."""

    @abstractmethod
    def total_mass(self) -> float:
        """Sum of the masses of the body and every link (kg), as the engine has them."""

    @abstractmethod
    def joint_world_positions(self, leg_joint: int = 0) -> np.ndarray:
        """(N, 3) world positions (m) of one joint of every leg (0 = coxa), in the current state."""

    @abstractmethod
    def set_joint_angles(self, angles: np.ndarray) -> None:
        """Pose the joints at (N, 3) angles (rad), at rest, in the current state (for checks)."""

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
    substeps = whole_steps(physics_step, control_step)
    if substeps is None:
        raise ValueError(
            f"{key}={physics_step} must divide sim.control_step={control_step} into a whole "
            "number of steps"
        )
    return substeps


# A body faster than this has blown up: the fastest evolved gaits throw the 236 kg body at up to
# 4.9 m/s (docs/walking.md); 50 m/s is ten times that, far from any walk.
MAX_BODY_SPEED = 50.0  # m/s


class EndCheck:
    """Decides, after each window step, whether an evaluation ends there, and why.

    Both engines use it: they hand it what they read anyway (the GPS trace, the body's up axis)
    and, only when a rule needs them, the links touching the ground. A simulation that blows up
    (a state that is not finite, an engine's own instability warning, or a body moving faster
    than ``MAX_BODY_SPEED``) always ends the evaluation; falls end it only under a ``StopRule``.

    Args:
        stop: the fall rule, or None (only blow-ups end an evaluation early).
        control_step: s per control step.
        link_names: the engine's link names, indexed as its contact reports index them.
        feet: the link indices of the feet.
    """

    def __init__(
        self,
        stop: StopRule | None,
        control_step: float,
        link_names: tuple[str, ...],
        feet: tuple[int, ...],
    ) -> None:
        self.stop = stop
        self.link_names = link_names
        self.feet = frozenset(feet)
        self.max_step_sq = (MAX_BODY_SPEED * control_step) ** 2  # (m per control step)^2
        self.min_up = None if stop is None else float(np.cos(np.deg2rad(stop.tilt_limit_deg)))
        self.needs_contacts = stop is not None and (
            stop.body_contact or stop.max_flight_steps is not None
        )
        self.flight_steps = 0

    def after_step(
        self,
        w: int,
        gps: np.ndarray,
        up_z: Callable[[], float],
        touching: Callable[[], Iterable[int]],
        warned: str = "",
    ) -> tuple[Ending, str] | None:
        """Why the evaluation ends after window step ``w``, or None if it goes on.

        Args:
            w: the window step just done.
            gps: the GPS trace so far (rows 0..w+1).
            up_z: gives the vertical component of the body's up axis (asked only under a rule).
            touching: gives the link indices touching the ground (asked only if a rule needs it).
            warned: the engine's own instability warning, if it raised one this step.
        """
        blown = self.unstable(w, gps, warned)
        if blown:
            return Ending.unstable, blown
        if self.stop is None:  # the paper's fitness: nothing else ends it
            return None
        return self.fall(up_z(), touching)

    def unstable(self, w: int, gps: np.ndarray, warned: str = "") -> str:
        """What blew up at window step ``w`` (``gps`` rows 0..w+1 filled), or "" if nothing did.

        Called every step of every evaluation, so it is written in plain floats (a few hundred
        nanoseconds), not numpy calls on 3-vectors.

        Args:
            w: the window step just done.
            gps: the GPS trace so far.
            warned: the engine's own instability warning, if it raised one this step.
        """
        if warned:
            return warned
        x, y, z = gps[w + 1].tolist()
        px, py, pz = gps[w].tolist()
        jump_sq = (x - px) ** 2 + (y - py) ** 2 + (z - pz) ** 2
        if jump_sq <= self.max_step_sq:  # False for NaN: NaN compares False with everything
            return ""
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
            return "the body's position is not finite"
        return (
            f"the body moved {math.sqrt(jump_sq):.3g} m in one control step "
            f"(over {MAX_BODY_SPEED:g} m/s)"
        )

    def fall(self, up_z: float, touching: Callable[[], Iterable[int]]) -> tuple[Ending, str] | None:
        """Whether the robot has fallen after this step, by the stop rule; None if it stands.

        Args:
            up_z: the vertical component of the body's up axis (cos of the tilt).
            touching: gives the link indices in contact with the ground (asked only if needed).
        """
        if self.stop is None:
            return None
        if up_z < self.min_up:
            tilt = float(tilt_deg(up_z))
            return Ending.tilt, f"tilted {tilt:.1f} deg (limit {self.stop.tilt_limit_deg:g})"
        if not self.needs_contacts:
            return None
        links = set(touching())
        if self.stop.body_contact:
            others = sorted(links - self.feet)
            if others:
                names = ", ".join(self._name(link) for link in others)
                return Ending.contact, f"{names} touched the ground"
        if self.stop.max_flight_steps is not None:
            self.flight_steps = 0 if links & self.feet else self.flight_steps + 1
            if self.flight_steps > self.stop.max_flight_steps:
                return Ending.flight, f"no foot on the ground for {self.flight_steps} steps"
        return None

    def _name(self, link: int) -> str:
        return "body" if link < 0 else self.link_names[link]


def ended_rollout(
    gps: np.ndarray,
    recorder: TraceBuffer | None,
    ended: tuple[Ending, str] | None,
    end_step: int,
) -> Rollout:
    """The rollout of the ``end_step`` window steps simulated, and why it ended there."""
    ending, detail = ended if ended is not None else (Ending.window, "")
    return Rollout(
        gps=gps[: end_step + 1],
        traces=recorder.finish(end_step) if recorder is not None else None,
        ending=ending,
        end_step=end_step,
        detail=detail,
    )


def up_axis_z(quaternion_xyzw):
    """The vertical component of a frame's z axis (the cosine of its tilt), from its (x, y, z, w)
    orientation: one quaternion (a float), or an array of them along the last axis."""
    q = quaternion_xyzw
    x, y = (q[..., 0], q[..., 1]) if isinstance(q, np.ndarray) else (q[0], q[1])
    return 1.0 - 2.0 * (x * x + y * y)


def tilt_deg(up_z):
    """The angle (deg) between a frame's z axis and the vertical, from :func:`up_axis_z`."""
    return np.degrees(np.arccos(np.clip(up_z, -1.0, 1.0)))


class TraceBuffer:
    """The arrays of one rollout's ``Traces``, filled step by step by an engine's recorder."""

    def __init__(self, n: int, n_links: int, control_step: float, legs: int) -> None:
        self.control_step = control_step
        self.legs = legs
        self.commanded = np.empty((n, legs * robot.N_JOINTS_PER_LEG))
        self.measured = np.empty((n, legs * robot.N_JOINTS_PER_LEG))
        self.base_position = np.empty((n, 3))
        self.base_orientation = np.empty((n, 4))
        self.foot_contact = np.zeros((n, legs), dtype=bool)
        self.link_position = np.empty((n, n_links, 3))
        self.link_orientation = np.empty((n, n_links, 4))

    def finish(self, n: int | None = None) -> Traces:
        """The traces of the first ``n`` steps (all by default): those that were simulated."""
        n = self.commanded.shape[0] if n is None else n
        shape = (n, self.legs, robot.N_JOINTS_PER_LEG)
        return Traces(
            time=(np.arange(n) + 1) * self.control_step,
            commanded=self.commanded[:n].reshape(shape),
            measured=self.measured[:n].reshape(shape),
            base_position=self.base_position[:n],
            base_orientation=self.base_orientation[:n],
            foot_contact=self.foot_contact[:n],
            link_position=self.link_position[:n],
            link_orientation=self.link_orientation[:n],
        )
