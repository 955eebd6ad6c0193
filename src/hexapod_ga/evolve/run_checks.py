"""The checks of a run's config that its types cannot make: values of the right type that are
still not allowed, each refused with one line naming the key, the value and what is allowed
(``hexapod_ga.config.usage.UsageError``). ``hexapod_ga.evolve.compose`` runs them on every
composed config; the replay and the robustness tests on a run folder's.
"""

from __future__ import annotations

from typing import Any

from hexapod_ga.config import robot
from hexapod_ga.config.choices import conditions
from hexapod_ga.config.settings import RunConfig, SimConfig, parse_ablate, whole_steps
from hexapod_ga.config.usage import UsageError
from hexapod_ga.evolve.strategies import STRATEGIES

# What a value of these keys may be, in the one line that refuses it
ALLOWED = {
    "ablate": f"none or a leg index 0-{robot.SIX_LEGS - 1}",  # of the wrong type: before the robot
    "seed": "an integer >= 0",
    "workers": "an integer >= 1",
    "budget": "a positive number of evaluations",
}


def _require(ok: bool, key: str, value: Any, allowed: str) -> None:
    if not ok:
        raise UsageError(key, value, allowed)


def check_run_config(cfg: RunConfig) -> None:
    """Values with the right type that are still not allowed."""
    _check_run(cfg)
    check_damage(cfg)
    _check_sim(cfg.sim)
    check_mujoco_config(cfg.sim)
    _check_controller(cfg)
    _check_ga(cfg)
    _check_fitness(cfg)


def _check_run(cfg: RunConfig) -> None:
    name = cfg.strategy.name
    _require(name in STRATEGIES, "strategy.name", name, "one of " + ", ".join(STRATEGIES))
    legs = cfg.robot.legs
    allowed_legs = "one of " + ", ".join(map(str, robot.LEG_COUNTS))
    _require(legs in robot.LEG_COUNTS, "robot.legs", legs, allowed_legs)
    allowed_ablate = f"none or a leg index 0-{legs - 1}"
    _require(str(cfg.ablate) in conditions(legs), "ablate", cfg.ablate, allowed_ablate)
    _require(cfg.seed >= 0, "seed", cfg.seed, ALLOWED["seed"])
    _require(cfg.workers >= 1, "workers", cfg.workers, ALLOWED["workers"])
    _require(cfg.budget > 0, "budget", cfg.budget, ALLOWED["budget"])


def _require_whole_steps(key: str, step: float, control_step: float) -> None:
    _require(
        whole_steps(step, control_step) is not None,
        key,
        step,
        f"> 0 and dividing sim.control_step={control_step} into whole steps",
    )


def _check_sim(sim: SimConfig) -> None:
    _require(sim.control_step > 0, "sim.control_step", sim.control_step, "> 0 seconds")
    _require_whole_steps("sim.physics_step", sim.physics_step, sim.control_step)
    _require(sim.window >= sim.control_step, "sim.window", sim.window, ">= one control step")
    _require(sim.settle_steps >= 0, "sim.settle_steps", sim.settle_steps, "an integer >= 0")
    _require(sim.solver_iterations >= 1, "sim.solver_iterations", sim.solver_iterations, ">= 1")
    _require(sim.friction >= 0, "sim.friction", sim.friction, ">= 0")


def check_mujoco_config(sim: SimConfig) -> None:
    """MuJoCo's own settings (``sim.mujoco``), checked whichever engine runs."""
    mj = sim.mujoco
    _require_whole_steps("sim.mujoco.timestep", mj.timestep, sim.control_step)
    _require(mj.iterations >= 1, "sim.mujoco.iterations", mj.iterations, ">= 1")
    _require(
        mj.contact_timeconst >= 2 * mj.timestep,
        "sim.mujoco.contact_timeconst",
        mj.contact_timeconst,
        f">= 2 x sim.mujoco.timestep = {2 * mj.timestep:g} s (MuJoCo's stable range)",
    )
    _require(mj.contact_dampratio > 0, "sim.mujoco.contact_dampratio", mj.contact_dampratio, "> 0")
    _require(mj.motor_damping > 0, "sim.mujoco.motor_damping", mj.motor_damping, "> 0 N m s/rad")
    _require(mj.armature >= 0, "sim.mujoco.armature", mj.armature, ">= 0 kg m^2")


def _check_controller(cfg: RunConfig) -> None:
    controller = cfg.controller
    _require(controller.frequency > 0, "controller.frequency", controller.frequency, "> 0")
    _require(
        controller.max_step_change_deg > 0,
        "controller.max_step_change_deg",
        controller.max_step_change_deg,
        "> 0 degrees",
    )


def _check_ga(cfg: RunConfig) -> None:
    ga = cfg.ga
    _require(ga.population_size >= 2, "ga.population_size", ga.population_size, ">= 2")
    _require(0 <= ga.elite_fraction < 1, "ga.elite_fraction", ga.elite_fraction, "in [0, 1)")
    probability = ga.mutation.probability
    _require(0 <= probability <= 1, "ga.mutation.probability", probability, "in [0, 1]")
    _require(ga.mutation.size >= 0, "ga.mutation.size", ga.mutation.size, ">= 0 rad")


def _check_fitness(cfg: RunConfig) -> None:
    weight = cfg.fitness.height_weight
    _require(weight >= 0, "fitness.height_weight", weight, ">= 0")
    fall = cfg.fitness.fall
    _require(
        0 < fall.tilt_limit_deg <= 90,
        "fitness.fall.tilt_limit_deg",
        fall.tilt_limit_deg,
        "an angle in (0, 90] degrees",
    )
    _require(
        fall.max_flight_time is None or fall.max_flight_time > 0,
        "fitness.fall.max_flight_time",
        fall.max_flight_time,
        "null (no limit) or > 0 seconds",
    )


def damage_boundaries(cfg: RunConfig) -> tuple[int, int]:
    """The evaluations a leg may fail at: multiples of the first from it to the second, the
    strategy's generation boundaries inside the budget (none if the second is smaller)."""
    strategy = STRATEGIES[cfg.strategy.name]
    size = strategy.generation_size(cfg.ga, cfg.robot.legs, parse_ablate(cfg.ablate))
    return size, (cfg.budget // size - 1) * size


def check_damage(cfg: RunConfig) -> None:
    """A leg the robot has, not the disabled one, failing at a generation boundary inside the
    budget; nothing to check without damage."""
    damage, legs = cfg.damage, cfg.robot.legs
    allowed_leg = f"none or a leg index 0-{legs - 1}"
    _require(str(damage.leg) in conditions(legs), "damage.leg", damage.leg, allowed_leg)
    if str(damage.leg) == "none":
        return
    _require(
        str(damage.leg) != str(cfg.ablate),
        "damage.leg",
        damage.leg,
        f"a leg other than the disabled one (ablate={cfg.ablate}): it is disabled from the start",
    )
    first, last = damage_boundaries(cfg)
    _require(
        first <= damage.at <= last and damage.at % first == 0,
        "damage.at",
        damage.at,
        f"a generation boundary of {cfg.strategy.name} inside the budget: a multiple of {first} "
        f"from {first} to {last}"
        if last >= first
        else f"a generation boundary inside the budget, and a budget of {cfg.budget} has one "
        f"{cfg.strategy.name} generation ({first} evaluations) at most",
    )
