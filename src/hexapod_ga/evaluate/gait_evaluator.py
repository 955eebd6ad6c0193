"""One evaluation: genome -> motor plan (controller) -> rollout (simulator) -> fitness.

This is the function everything else stands on: simulate one gait of the Mantis for the window
(20 s by default) and return its fitness. ``GaitEvaluator.evaluate`` is the plain, fast path
(fitness, and why and when the evaluation ended); ``GaitEvaluator.rollout(..., record=True)``
also returns the per-step traces for replays.

Under the walking fitness the simulator stops at the first fall (``StopRule`` from
``fitness.fall``) and the fitness is the paper's distance up to there. Under either fitness a
simulation that blows up is stopped and failed: its fitness is ``FAILED_FITNESS`` and its
ending ``unstable``, never a distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import (
    AblateMode,
    ControllerConfig,
    FitnessConfig,
    RunConfig,
    SimConfig,
    parse_ablate,
)
from hexapod_ga.evaluate.controller import motor_plan
from hexapod_ga.evaluate.fitness import FAILED_FITNESS
from hexapod_ga.evaluate.fitness import fitness as fitness_of
from hexapod_ga.sim import Rollout, open_simulator
from hexapod_ga.sim.simulator import Ending, MotorPlan, StopRule


def validate_genome(genome: np.ndarray, mantis: robot.Mantis) -> np.ndarray:
    """Return the genome as a float array, or raise ValueError naming what is wrong.

    Args:
        genome: ``(N, 3, 3)`` for the robot's N legs.
        mantis: the robot.
    """
    genome = np.asarray(genome, dtype=float)
    if genome.shape != mantis.genome_shape:
        raise ValueError(
            f"genome has shape {genome.shape}; expected {mantis.genome_shape} "
            f"({mantis.legs} legs, 3 joints, 3 parameters A, phi, O)"
        )
    bad = ~np.isfinite(genome)
    if bad.any():
        leg, joint, param = np.argwhere(bad)[0]
        raise ValueError(
            f"genome holds a non-finite value ({genome[leg, joint, param]}) at "
            f"{mantis.leg_names[leg]} {robot.JOINT_NAMES[joint]} {robot.PARAM_NAMES[param]}; "
            "every number must be finite"
        )
    return genome


def validate_ablation(
    ablate: int | None, mode: AblateMode | str, mantis: robot.Mantis | None = None
) -> tuple[int | None, AblateMode]:
    """Check a disabled leg (of ``mantis``, six-legged by default) and mode; return them
    normalised, or raise ValueError."""
    mantis = robot.mantis() if mantis is None else mantis
    ablate = mantis.check_leg(ablate, "ablate", optional=True)
    try:
        mode = AblateMode(mode)
    except ValueError:
        allowed = ", ".join(m.value for m in AblateMode)
        raise ValueError(f"ablate_mode={mode!r} is not known; allowed: {allowed}") from None
    return ablate, mode


@dataclass(frozen=True)
class EvaluationSettings:
    """Everything one evaluation depends on besides the genome (picklable, for workers)."""

    sim: SimConfig = field(default_factory=SimConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    fitness: FitnessConfig = field(default_factory=FitnessConfig)
    ablate: int | None = None
    ablate_mode: AblateMode = AblateMode.locked
    # legs failed on top of `ablate`, (leg, mode) each: the robustness tests' failed legs
    failed: tuple[tuple[int, AblateMode], ...] = ()
    legs: int = robot.SIX_LEGS  # the robot, robot.mantis(legs)

    def __post_init__(self) -> None:
        object.__setattr__(self, "legs", robot.check_leg_count(self.legs))
        ablate, mode = validate_ablation(self.ablate, self.ablate_mode, self.mantis)
        object.__setattr__(self, "ablate", ablate)
        object.__setattr__(self, "ablate_mode", mode)

    @property
    def mantis(self) -> robot.Mantis:
        """The robot every evaluation simulates."""
        return robot.mantis(self.legs)

    @property
    def window_steps(self) -> int:
        """Control steps in the evaluation window (625 for 20 s of 32 ms)."""
        return int(round(self.sim.window / self.sim.control_step))

    @property
    def stop_rule(self) -> StopRule | None:
        """When the simulator ends an evaluation at a fall: under the walking fitness only."""
        if not self.fitness.stops_at_fall:
            return None
        fall = self.fitness.fall
        flight = fall.max_flight_time
        return StopRule(
            tilt_limit_deg=fall.tilt_limit_deg,
            body_contact=fall.body_contact,
            # more than this many whole steps in the air is a fall
            max_flight_steps=None
            if flight is None
            else math.floor(flight / self.sim.control_step + 1e-9),
        )


def evaluation_settings(cfg: RunConfig, damaged: bool = True) -> EvaluationSettings:
    """The settings of the evaluations of a run with this config: with its damaged leg failed
    (``cfg.damage``: the run's settings from the damage on, its best gait's), or, with
    ``damaged=False``, as they are before the damage."""
    failed = ()
    if damaged and str(cfg.damage.leg) != "none":
        failed = ((int(cfg.damage.leg), AblateMode(cfg.damage.mode)),)
    return EvaluationSettings(
        sim=cfg.sim,
        controller=cfg.controller,
        fitness=cfg.fitness,
        ablate=parse_ablate(cfg.ablate),
        ablate_mode=cfg.ablate_mode,
        failed=failed,
        legs=cfg.robot.legs,
    )


def with_leg_failed(cfg: RunConfig, evaluation: int | np.ndarray) -> bool | np.ndarray:
    """Whether a run with this config simulated its evaluation ``evaluation`` (0-based; or an
    array of them) with its damaged leg failed: from ``cfg.damage.at`` on, never without a
    damage. The settings it was simulated with are ``evaluation_settings(cfg, damaged=...)``."""
    if str(cfg.damage.leg) == "none":
        return np.zeros(np.shape(evaluation), dtype=bool) if np.ndim(evaluation) else False
    failed = np.asarray(evaluation) >= int(cfg.damage.at)
    return failed if np.ndim(evaluation) else bool(failed)


@dataclass(frozen=True)
class Evaluation:
    """The outcome of one evaluation.

    Attributes:
        fitness: m; ``FAILED_FITNESS`` for an unstable simulation.
        ending: why it ended (``Ending``).
        end_step: window steps simulated.
        detail: what ended it, for people ("" when the window ran to its end).
    """

    fitness: float
    ending: Ending
    end_step: int
    detail: str = ""


class GaitEvaluator:
    """Simulates gaits of the Mantis and scores them; holds one simulator for its lifetime.

    Args:
        settings: simulation, controller, fitness and ablation settings, and the robot.
        urdf_path: the robot's model; ``settings.mantis.urdf_path`` by default.
    """

    def __init__(self, settings: EvaluationSettings, urdf_path: Path | str | None = None):
        self.settings = settings
        self.simulator = open_simulator(settings.sim, settings.mantis, urdf_path)

    def plan(self, genome: np.ndarray) -> MotorPlan:
        s = self.settings
        return motor_plan(
            validate_genome(genome, s.mantis),
            controller=s.controller,
            control_step=s.sim.control_step,
            settle_steps=s.sim.settle_steps,
            window_steps=s.window_steps,
            ablate=s.ablate,
            ablate_mode=s.ablate_mode,
            failed=s.failed,
        )

    def rollout(
        self, genome: np.ndarray, record: bool = False, fitness: FitnessConfig | None = None
    ) -> tuple[float, Rollout]:
        """Fitness and rollout of one gait.

        Args:
            genome: (N, 3, 3) gait.
            record: also return the per-step traces.
            fitness: score by this fitness instead of the settings' own (the same simulator).
        """
        settings = self.settings if fitness is None else replace(self.settings, fitness=fitness)
        result = self.simulator.run(self.plan(genome), record=record, stop=settings.stop_rule)
        if result.ending is Ending.unstable:
            return FAILED_FITNESS, result
        return fitness_of(result.gps, settings.fitness), result

    def evaluate(self, genome: np.ndarray) -> Evaluation:
        """Fitness of one gait, and why and when its evaluation ended."""
        fitness, result = self.rollout(genome)
        return Evaluation(fitness, result.ending, result.end_step, result.detail)

    def fitness(self, genome: np.ndarray) -> float:
        """Fitness (m) of one gait."""
        return self.rollout(genome)[0]

    def close(self) -> None:
        self.simulator.close()

    def __enter__(self) -> GaitEvaluator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
