"""From command-line overrides to a checked ``RunConfig``: Hydra composition and value checks.

A user's mistake gets one line that names the key, the value and what is allowed
(``ConfigError``); ``__main__`` turns it into exit code 2. Hydra's structured configs catch wrong
types and unknown keys when the config is composed; ``check_run_config`` catches values that have
the right type but are not allowed (``ablate=6``, ``seed=-1``, ``workers=0``, ...).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from hexapod_ga.config import robot
from hexapod_ga.config.choices import CONF_DIR, conditions, group_options
from hexapod_ga.config.settings import (
    SIX_LEGS,
    Engine,
    FitnessConfig,
    RunConfig,
    SimConfig,
    legs_folder,
    whole_budget,
    whole_steps,
)
from hexapod_ga.evolve.strategies import STRATEGIES

GROUPS = ("strategy", "fitness", "scale")


class ConfigError(ValueError):
    """A configuration value a user gave that is not allowed."""

    def __init__(self, key: str, value: Any, allowed: str) -> None:
        self.key, self.value, self.allowed = key, value, allowed
        super().__init__(f"{key}={value} is not allowed: {allowed}")


def by_engine(engine: str, pybullet: Any, mujoco: Any) -> Any:
    """``${by_engine:${sim.engine},A,B}`` in ``conf/``: A under PyBullet, B under MuJoCo.

    A scale that must fit a time (the laptop demo) depends on the engine's speed.
    """
    values = {Engine.pybullet: pybullet, Engine.mujoco: mujoco}
    try:
        return values[Engine(engine)]
    except ValueError:
        allowed = ", ".join(e.value for e in Engine)
        raise ValueError(f"sim.engine={engine} is not known; allowed: {allowed}") from None


def register_resolvers() -> None:
    """The resolvers ``conf/`` and ``RunConfig`` use (idempotent): ``by_engine``;
    ``legs_folder`` (the run folder's segment of ``robot.legs``); ``whole_budget`` (a scale's
    budget in whole generations at ``robot.legs``: ``hexapod_ga.config.settings.whole_budget``)."""
    OmegaConf.register_new_resolver("by_engine", by_engine, replace=True)
    OmegaConf.register_new_resolver("legs_folder", legs_folder, replace=True)
    OmegaConf.register_new_resolver("whole_budget", whole_budget, replace=True)


def register_configs() -> None:
    """Store the schemas in Hydra's ConfigStore and the resolvers (idempotent)."""
    # imported here: the commands that only rebuild a run's config (replay, robustness) spend
    # no 0.3 s on importing Hydra
    from hydra.core.config_store import ConfigStore

    register_resolvers()
    cs = ConfigStore.instance()
    cs.store(name="run_schema", node=RunConfig)
    for name, strategy in STRATEGIES.items():  # conf/strategy/<name>.yaml names <name>_schema
        cs.store(group="strategy", name=f"{name}_schema", node=strategy.config_type)
    cs.store(group="fitness", name="fitness_schema", node=FitnessConfig)


def check_group_choices(overrides: list[str]) -> None:
    """Unknown ``strategy=``/``scale=`` choices, caught before Hydra's longer message."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    try:
        parsed = OverridesParser.create().parse_overrides(overrides)
    except Exception as exc:  # Hydra's parse error: name the override that failed
        raise ConfigError("override", " ".join(overrides), f"not Hydra syntax ({exc})") from None
    for override in parsed:
        key = override.key_or_group
        if key in GROUPS and override.value_type is not None:
            value = override.value()
            options = group_options(key)
            if isinstance(value, str) and value not in options:
                raise ConfigError(key, value, "one of " + ", ".join(options))


def _explain(exc: BaseException) -> ConfigError:
    """Turn an OmegaConf/Hydra composition error into a ConfigError."""
    from omegaconf.errors import OmegaConfBaseException

    cause: BaseException | None = exc
    while cause is not None and not isinstance(cause, OmegaConfBaseException):
        cause = cause.__cause__ or cause.__context__
    if isinstance(cause, OmegaConfBaseException):
        key = getattr(cause, "full_key", None) or "config"
        msg = str(getattr(cause, "msg", None) or cause).splitlines()[0]
        value = getattr(cause, "value", None)
        return ConfigError(str(key), "?" if value is None else value, msg)
    first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return ConfigError("config", "?", first)


def compose_config(overrides: list[str]) -> DictConfig:
    """Compose ``conf/config.yaml`` with overrides, as ``python -m hexapod_ga`` would."""
    from hydra import compose, initialize_config_dir

    register_configs()
    check_group_choices(overrides)
    try:
        with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
            return compose(config_name="config", overrides=overrides)
    except Exception as exc:
        raise _explain(exc) from None


def to_run_config(cfg: DictConfig) -> tuple[RunConfig, dict[str, Any]]:
    """The typed config and its resolved plain form (for the manifest), checked.

    The resolved form names ``robot`` only for a Mantis other than the six-legged one: a
    six-legged run's manifest is the one it had before the leg count was a key, and a manifest
    without ``robot`` is six-legged (``run_config_from_dict``).
    """
    try:
        resolved = OmegaConf.to_container(cfg, resolve=True, enum_to_str=True)
        run_cfg = OmegaConf.to_object(cfg)
    except Exception as exc:
        raise _explain(exc) from None
    check_run_config(run_cfg)
    if run_cfg.robot.legs == SIX_LEGS:
        resolved.pop("robot", None)
    return run_cfg, resolved


def _require(ok: bool, key: str, value: Any, allowed: str) -> None:
    if not ok:
        raise ConfigError(key, value, allowed)


def check_run_config(cfg: RunConfig) -> None:
    """Values with the right type that are still not allowed."""
    _check_run(cfg)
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
    _require(
        str(cfg.ablate) in conditions(legs),
        "ablate",
        cfg.ablate,
        f"none or a leg index 0-{legs - 1}",
    )
    _require(cfg.seed >= 0, "seed", cfg.seed, "an integer >= 0")
    _require(cfg.workers >= 1, "workers", cfg.workers, "an integer >= 1")
    _require(cfg.budget > 0, "budget", cfg.budget, "a positive number of evaluations")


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


def check_out_dir(out: str) -> Path:
    """The run folder, made if needed; ConfigError if it cannot be written."""
    from hexapod_ga.runfolder.atomic import check_writable

    path = Path(out)
    try:
        check_writable(path)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise ConfigError(
            "out", out, f"a folder that can be created and written ({reason})"
        ) from None
    return path


def run_config_from_dict(resolved: dict[str, Any]) -> RunConfig:
    """Rebuild the typed config of a run from its resolved form (e.g. ``manifest.json``)."""
    register_resolvers()
    strategy_type = STRATEGIES[resolved["strategy"]["name"]].config_type
    rest = {k: v for k, v in resolved.items() if k != "strategy"}
    cfg = OmegaConf.merge(OmegaConf.structured(RunConfig), rest)
    cfg.strategy = OmegaConf.merge(OmegaConf.structured(strategy_type), resolved["strategy"])
    return OmegaConf.to_object(cfg)
