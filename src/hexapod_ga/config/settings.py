"""Typed settings: Hydra structured configs, used as plain parameter objects by the science code.

Each default names its source: [paper] the paper's words, [authors] the authors' public Webots
code (Webots; their choices are listed in ``docs/model.md``), [mantis] the Webots Mantis model
(``docs/model.md``, from Webots' ``Mantis.proto``), [study] this project's own measurement
(docs/physics-study.md),
[choice] a choice made here where nothing else decides, with its reason in the docs.

The dataclasses import nothing from Hydra: the simulator, the controller, the operators and the
strategies take them as ordinary arguments (``OmegaConf.to_object`` turns a composed config into
these instances).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from omegaconf import MISSING

from hexapod_ga.config.robot import SIX_LEGS


class Engine(StrEnum):
    """Which physics engine simulates the Mantis (``hexapod_ga.sim``)."""

    pybullet = "pybullet"  # the reference engine
    mujoco = "mujoco"  # the second engine: faster, and a cross-check of the conclusions


class MujocoIntegrator(StrEnum):
    """MuJoCo's numerical integrators (``mjtIntegrator``)."""

    euler = "euler"  # semi-implicit Euler; MuJoCo's default
    implicitfast = "implicitfast"  # velocity-dependent forces (the motors' kv) implicit
    implicit = "implicit"  # as implicitfast, with the full (non-symmetric) derivatives
    rk4 = "rk4"  # fourth-order Runge-Kutta


class MujocoCone(StrEnum):
    """MuJoCo's friction cone (``mjtCone``)."""

    pyramidal = "pyramidal"  # MuJoCo's default
    elliptic = "elliptic"


class AblateMode(StrEnum):
    """What a disabled leg does."""

    locked = "locked"  # [authors] its motors hold the standing pose
    limp = "limp"  # no motor torque: the joints swing free
    lifted = "lifted"  # folded up off the ground and held there


class DistanceKind(StrEnum):
    """Which displacement the fitness measures."""

    euclidean = "euclidean"  # [paper] horizontal Euclidean distance from the start
    forward = "forward"  # displacement along +x only (the paper also says "on the X-axis")


class FitnessName(StrEnum):
    """Which fitness scores a gait (``hexapod_ga.evaluate.fitness``); the run folder's path carries
    it."""

    paper = "paper"  # [paper] the largest distance from the start over the whole window
    walking = "walking"  # [choice] the paper's distance up to the first fall (docs/walking.md)


class Viewer(StrEnum):
    """Who watches a run as it goes (``hexapod_ga.tracking.live_view``); never its results."""

    none = "none"  # nobody: the run prints its progress line only
    live = "live"  # the rerun viewer: fitness, spread, cost and the best gait, each generation


class MutationKind(StrEnum):
    """Which mutation operator makes children (``hexapod_ga.evolve.operators``).

    With ``per_joint``, set ``ga.mutation.probability=0.1`` for the authors' rate.
    """

    single_point = "single_point"  # [paper] one number of each child leg chromosome
    per_joint = "per_joint"  # [authors] each joint w.p. `probability`: A, phi and O all perturbed


@dataclass
class MujocoConfig:
    """MuJoCo's own physics settings (``sim.engine=mujoco``); see docs/mujoco.md. Times in s."""

    timestep: float = 0.002  # [study] cheapest step keeping the 1 ms ranking (rho >= 0.95)
    integrator: MujocoIntegrator = MujocoIntegrator.implicitfast  # [study]
    iterations: int = 50  # [study] constraint solver iterations (MuJoCo's default is 100)
    contact_timeconst: float = 0.02  # [study] solref[0], contact stiffness as a time constant
    contact_dampratio: float = 1.0  # [study] solref[1]: critical damping, MuJoCo's default
    cone: MujocoCone = MujocoCone.pyramidal  # [study] friction cone
    motor_damping: float = 3000.0  # [study] kv (N m s/rad): how hard the servo holds gain*error
    armature: float = 0.5  # [study] kg m^2 of rotor inertia per joint (PyBullet has none)


@dataclass
class SimConfig:
    """Simulation settings. Times in seconds."""

    engine: Engine = Engine.pybullet  # [choice] the reference; see docs/mujoco.md for mujoco
    control_step: float = 0.032  # [paper] one "timestep"
    physics_step: float = 0.008  # [study] PyBullet: cheapest step keeping the 1 ms ranking
    solver_iterations: int = 50  # [study] PyBullet
    window: float = 20.0  # [paper] evaluation window
    settle_steps: int = 10  # [authors] control steps before the window starts
    gravity: float = 9.81  # [paper] standard gravity
    friction: float = 1.0  # [choice] lateral Coulomb friction, "moderate grip" (rubber on concrete)
    motor_gain: float = 10.0  # [mantis] Webots P-gain: joint velocity = gain * error
    max_velocity: float = 10.0  # [mantis] rad/s
    settle_time: float = 3.0  # [choice] seconds the standing pose settles once, before saveState
    mujoco: MujocoConfig = field(default_factory=MujocoConfig)


@dataclass
class ControllerConfig:
    frequency: float = 0.5  # [authors] Hz, shared by all joints (the paper: "fixed")
    max_step_change_deg: float = 5.0  # [paper] per control step


@dataclass
class FallConfig:
    """What ends an evaluation under the walking fitness: the robot has fallen (docs/walking.md).

    Checked at the end of every control step of the window.
    """

    tilt_limit_deg: float = 45.0  # [study] the body's up axis this far from the vertical
    body_contact: bool = True  # [choice] any link other than a foot touching the ground
    max_flight_time: float | None = None  # [study] s with every foot off the ground; None: no limit


@dataclass
class FitnessConfig:
    """The fitness group (``conf/fitness/``): ``fitness=paper`` (default) or ``fitness=walking``."""

    name: FitnessName = FitnessName.paper
    distance: DistanceKind = DistanceKind.euclidean  # [paper]
    height_weight: float = 0.0  # [paper] 0; the authors' code used 0.2 x mean body height
    fall: FallConfig = field(default_factory=FallConfig)  # used by the walking fitness only

    @property
    def stops_at_fall(self) -> bool:
        """Whether an evaluation ends at the first control step where the robot has fallen."""
        return FitnessName(self.name) is FitnessName.walking


@dataclass
class MutationConfig:
    kind: MutationKind = MutationKind.single_point  # [paper]
    probability: float = 1.0  # per child leg chromosome (single_point) or per joint (per_joint)
    size: float = 0.05  # [authors] rad, half-width of the uniform perturbation


@dataclass
class InitConfig:
    """[authors] initial ranges (rad); offsets are then clipped into each joint's range."""

    amplitude: tuple[float, float] = (0.0, 0.5)
    phase: tuple[float, float] = (0.0, 6.283185307179586)
    offset: tuple[float, float] = (-0.5, 0.5)


@dataclass
class GAConfig:
    population_size: int = 50  # [paper] per leg
    elite_fraction: float = 0.5  # [authors] top half survives; 0 gives pure roulette
    mutation: MutationConfig = field(default_factory=MutationConfig)
    init: InitConfig = field(default_factory=InitConfig)


@dataclass
class StrategyConfig:
    name: str = MISSING


@dataclass
class DamageConfig:
    """A leg that fails in the middle of a run (``docs/damage.md``): from evaluation ``at`` on,
    every gait is simulated with leg ``leg`` failed in ``mode``; the strategy is not told and
    goes on evolving every leg's numbers."""

    leg: str = "none"  # "none" or a leg index 0 to robot.legs - 1
    at: int = 0  # the evaluation the leg fails at: a generation boundary inside the budget
    mode: AblateMode = AblateMode.locked


@dataclass
class RobotConfig:
    """Which Mantis evolves (``hexapod_ga.config.robot``; docs/model.md)."""

    legs: int = SIX_LEGS  # [mantis] six; 4 or 8: the Mantis with a leg pair fewer or more


# A run's folder, fixed by its identity: ``RunConfig.out``'s default, and the workflow's path
# (``hexapod_ga.runfolder.layout``). ``{legs}`` is ``legs_folder(legs)``: nothing for the
# six-legged Mantis, so that its runs keep the paths they had before the leg count was a key;
# a folder ``legs-8`` below the scale's for eight legs. ``{damage}`` is nothing without damage,
# a folder ``damage-1-locked-at-600`` below the condition's with it (``hexapod_ga.config.damage``).
RUN_DIR = (
    "data/runs/{engine}/{fitness}/{scale}{legs}/{strategy}/ablate-{ablate}{damage}/seed-{seed}"
)


def legs_folder(legs: int) -> str:
    """What a leg count adds to the path after the scale: ``""`` for six legs, ``"/legs-8"``."""
    return "" if int(legs) == SIX_LEGS else f"/legs-{int(legs)}"


@dataclass
class RunConfig:
    """The whole configuration of one run (``python -m hexapod_ga``)."""

    strategy: Any = MISSING
    scale: str = MISSING  # set by the scale group: smoke, demo, study or paper
    budget: int = MISSING  # evaluations (simulated gaits) per run
    ablate: str = "none"  # "none" or a leg index 0 to robot.legs - 1 (hexapod_ga.config.robot)
    ablate_mode: AblateMode = AblateMode.locked
    seed: int = 0
    workers: int = 1
    out: str = RUN_DIR.format(
        engine="${sim.engine}",
        fitness="${fitness.name}",
        scale="${scale}",
        legs="${legs_folder:${robot.legs}}",
        strategy="${strategy.name}",
        ablate="${ablate}",
        damage="${damage_folder:${damage.leg},${damage.mode},${damage.at}}",
        seed="${seed}",
    )
    progress: bool = True
    viewer: Viewer = Viewer.none  # [choice] how the run is watched: no part of its identity
    reuse: bool = True  # [choice] a gait bit-identical to one already simulated gets its fitness
    robot: RobotConfig = field(default_factory=RobotConfig)
    damage: DamageConfig = field(default_factory=DamageConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    fitness: FitnessConfig = field(default_factory=FitnessConfig)
    ga: GAConfig = field(default_factory=GAConfig)


def parse_ablate(ablate: str) -> int | None:
    """``RunConfig.ablate`` as a leg: ``"none"`` -> None, ``"2"`` -> 2 (the value is validated
    when the config is read)."""
    return None if str(ablate) == "none" else int(ablate)


EFFECTIVE_GENERATION = 50  # [paper] evaluations in one effective generation


def whole_budget(budget: int, legs: int) -> int:
    """The budget nearest ``budget`` that is whole coevolution generations of ``legs`` legs
    (``legs`` x 50 evaluations; a tie goes up), hence whole generations of every strategy with
    all legs working: a scale's budget at ``robot.legs`` (``conf/scale/*.yaml``). 1500 stays
    1500 on six legs and becomes 1600 on four (1500 / 200 = 7.5) and on eight (3.75 x 400)."""
    generation = int(legs) * EFFECTIVE_GENERATION
    return max(1, math.floor(int(budget) / generation + 0.5)) * generation


def whole_steps(step: float, control_step: float) -> int | None:
    """How many steps of ``step`` seconds make one control step; None unless that is a whole
    number >= 1 (to 1e-9). Both engines' physics steps must divide the control step."""
    if not step > 0:
        return None
    n = control_step / step
    if abs(n - round(n)) > 1e-9 or round(n) < 1:
        return None
    return int(round(n))
