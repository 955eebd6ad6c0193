"""From command-line overrides to a checked ``RunConfig``: Hydra composition and value checks.

A user's mistake gets one line that names the key, the value as typed and what is allowed
(``UsageError``, :mod:`hexapod_ga.config.usage`); the command turns it into exit code 2. Before
composing, every override's key is checked against the schema (a key the schema does not have is
refused, ``+key=...`` included) and every group's choice against ``conf/``; Hydra's structured
configs then catch wrong types, which are said in the schema's words (``an integer >= 0``, ``true
or false``), not OmegaConf's; ``check_run_config`` catches values that have the right type but are
not allowed (``ablate=6``, ``seed=-1``, ``workers=0``, ...).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from hexapod_ga.config import robot
from hexapod_ga.config.choices import CONF_DIR, ENGINES, FITNESSES, group_options
from hexapod_ga.config.damage import damage_folder
from hexapod_ga.config.settings import (
    SIX_LEGS,
    AblateMode,
    Engine,
    FitnessConfig,
    RunConfig,
    Viewer,
    legs_folder,
    whole_budget,
)
from hexapod_ga.config.usage import UsageError
from hexapod_ga.evolve.run_checks import ALLOWED, check_run_config
from hexapod_ga.evolve.strategies import STRATEGIES

GROUPS = ("strategy", "fitness", "scale")


# What a key allows, where the schema's type alone does not say it: the same words for a value of
# the wrong type (seed=abc) and for one of the right type that is not allowed (seed=-1)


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


def choices(name: str, legs: int = SIX_LEGS) -> str:
    """``${choices:NAME}`` in ``conf/`` (the help page): the names a key may take, from where
    they are defined (the strategies' registry, ``conf/scale/``, the settings, the robot)."""
    names = {
        "strategy": list(STRATEGIES),
        "scale": group_options("scale"),
        "fitness": list(FITNESSES),
        "engine": list(ENGINES),
        "ablate_mode": [mode.value for mode in AblateMode],
        "viewer": [viewer.value for viewer in Viewer],
        "legs": [f"{leg} {label}" for leg, label in enumerate(robot.mantis(int(legs)).leg_names)],
        "leg_counts": [str(n) for n in robot.LEG_COUNTS],
    }
    return ", ".join(names[name])


def register_resolvers() -> None:
    """The resolvers ``conf/`` and ``RunConfig`` use (idempotent): ``by_engine``; ``choices``
    (the help page's lists); ``absolute`` (a ``-m`` sweep's run folders);
    ``legs_folder`` (the run folder's segment of ``robot.legs``); ``whole_budget`` (a scale's
    budget in whole generations at ``robot.legs``: ``hexapod_ga.config.settings.whole_budget``)."""
    OmegaConf.register_new_resolver("by_engine", by_engine, replace=True)
    OmegaConf.register_new_resolver("legs_folder", legs_folder, replace=True)
    OmegaConf.register_new_resolver("damage_folder", damage_folder, replace=True)
    OmegaConf.register_new_resolver("whole_budget", whole_budget, replace=True)
    OmegaConf.register_new_resolver("choices", choices, replace=True)
    # hydra.sweep.subdir: a -m sweep's run folder, wherever the sweep's own folder is
    OmegaConf.register_new_resolver("absolute", os.path.abspath, replace=True)


def register_configs() -> None:
    """Store the schemas in Hydra's ConfigStore and the resolvers (idempotent)."""
    # imported here: the commands that only rebuild a run's config (replay, robustness) spend
    # no 0.3 s on importing Hydra
    from hydra.core.config_store import ConfigStore

    cs = ConfigStore.instance()
    cs.store(name="run_schema", node=RunConfig)
    for name, strategy in STRATEGIES.items():  # conf/strategy/<name>.yaml names <name>_schema
        cs.store(group="strategy", name=f"{name}_schema", node=strategy.config_type)
    cs.store(group="fitness", name="fitness_schema", node=FitnessConfig)
    register_resolvers()


def default_strategy() -> str:
    """The strategy ``conf/config.yaml`` chooses when no ``strategy=`` is given."""
    defaults = OmegaConf.load(CONF_DIR / "config.yaml").defaults
    return next(e["strategy"] for e in defaults if isinstance(e, DictConfig) and "strategy" in e)


def schema(strategy: str) -> DictConfig:
    """Every key a run of ``strategy`` has, with its type: the schema, no ``conf/`` values."""
    node = OmegaConf.structured(RunConfig)
    node.strategy = OmegaConf.structured(STRATEGIES[strategy].config_type)
    return node


def parse_overrides(overrides: list[str]) -> list[Any]:
    """Hydra's parse of the overrides; ``UsageError`` naming the one that is not Hydra syntax."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parser = OverridesParser.create()
    for text in overrides:
        try:
            parser.parse_overrides([text])
        except Exception as exc:  # Hydra's parse error, several lines: keep its first
            key, _, value = text.partition("=")
            first = str(exc).strip().splitlines()[0]
            raise UsageError(key, value, f"KEY=VALUE in Hydra's syntax ({first})") from None
    return parser.parse_overrides(overrides)


def _typed(override: Any) -> tuple[str, str]:
    """An override's key and value as the user typed them (``+foo``, ``[1,2]``)."""
    key, _, value = override.input_line.partition("=")
    return key, value


def unknown_key(key: str, node: DictConfig) -> str:
    """What is allowed in place of a key the schema does not have: the keys beside it."""
    parent, _, _ = key.rpartition(".")
    where = f"{parent}'s keys are" if parent else "the keys are"
    return f"not a key of the configuration; {where} {', '.join(map(str, node.keys()))}"


def check_overrides(overrides: list[str]) -> None:
    """Every override's key is in the schema (or Hydra's own) and every group's choice in
    ``conf/``, before Hydra composes: ``UsageError`` otherwise."""
    parsed = parse_overrides(overrides)
    strategy = default_strategy()
    for override in parsed:
        key, value = _typed(override)
        name = override.key_or_group
        if name == "hydra" or name.startswith(("hydra.", "hydra/")):
            continue  # Hydra's own keys: Hydra checks them
        if override.is_delete():
            raise UsageError(key, value, "a key of the run's configuration cannot be removed")
        if name in GROUPS and override.value_type is not None and not override.is_sweep_override():
            options = group_options(name)
            if not isinstance(override.value(), str) or override.value() not in options:
                raise UsageError(key, value, "one of " + ", ".join(options))
            if name == "strategy":
                strategy = override.value()
    for override in parsed:
        key, value = _typed(override)
        name = override.key_or_group
        if name in GROUPS or name == "hydra" or name.startswith(("hydra.", "hydra/")):
            continue
        _check_key(key, value, name, schema(strategy))
        if override.is_add():
            raise UsageError(key, value, f"{name} is already a key: set it with {name}={value}")


def _check_key(key: str, value: str, name: str, root: DictConfig) -> None:
    """``name`` (dotted) is a key of the schema ``root``; ``UsageError`` naming the keys beside
    the first part that is not."""
    node: Any = root
    parts = name.split(".")
    for i, part in enumerate(parts):
        if not isinstance(node, DictConfig):
            raise UsageError(key, value, f"{'.'.join(parts[:i])} has no keys below it")
        if part not in list(node.keys()):  # `in node` is False for a key whose value is missing
            raise UsageError(key, value, unknown_key(".".join(parts[: i + 1]), node))
        node = node._get_node(part)


def allowed_value(key: str, strategy: str) -> str:
    """What a key allows, in the schema's words: ``ALLOWED``'s, else its type's."""
    from omegaconf.nodes import BooleanNode, EnumNode, FloatNode, IntegerNode, StringNode

    if key in ALLOWED:
        return ALLOWED[key]
    node = _node(schema(strategy), key)
    optional = " or null" if node is not None and node._is_optional() else ""
    if isinstance(node, EnumNode):
        return "one of " + ", ".join(member.value for member in node.enum_type) + optional
    kinds = {
        BooleanNode: "true or false",
        IntegerNode: "an integer",
        FloatNode: "a number",
        StringNode: "a string",
    }
    for kind, words in kinds.items():
        if isinstance(node, kind):
            return words + optional
    if isinstance(node, DictConfig):
        return f"a group of keys ({', '.join(map(str, node.keys()))}), each set on its own"
    return "a value of the schema's type (python -m hexapod_ga --cfg job shows every key)"


def _node(root: DictConfig, key: str) -> Any:
    """The schema's node of a dotted key; None if the schema has no such key."""
    node: Any = root
    for part in key.split("."):
        if not isinstance(node, DictConfig) or part not in list(node.keys()):
            return None
        node = node._get_node(part)
    return node


def _explain(exc: BaseException, overrides: list[str]) -> UsageError:
    """Turn an OmegaConf/Hydra composition error into a UsageError, in the schema's words."""
    from omegaconf.errors import OmegaConfBaseException

    cause: BaseException | None = exc
    while cause is not None and not isinstance(cause, OmegaConfBaseException):
        cause = cause.__cause__ or cause.__context__
    typed = dict(text.partition("=")[::2] for text in overrides)
    strategy = typed.get("strategy", default_strategy())
    hydra_keys = [key for key in typed if key.lstrip("+~").startswith("hydra")]
    if hydra_keys and str(getattr(cause, "full_key", "")).startswith("hydra"):
        first = str(getattr(cause, "msg", None) or cause).splitlines()[0]
        key = hydra_keys[0]
        return UsageError(key, typed[key], f"a key of Hydra's own configuration ({first})")
    if isinstance(cause, OmegaConfBaseException):
        key = str(getattr(cause, "full_key", None) or "config")
        value = typed.get(key, getattr(cause, "value", None))
        if strategy in STRATEGIES and _node(schema(strategy), key) is not None:
            return UsageError(key, value, allowed_value(key, strategy))
        msg = str(getattr(cause, "msg", None) or cause).splitlines()[0]
        return UsageError(key, value, msg)
    first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return UsageError("config", " ".join(overrides), first)


def compose_config(overrides: list[str]) -> DictConfig:
    """Compose ``conf/config.yaml`` with overrides, as ``python -m hexapod_ga`` would."""
    from hydra import compose, initialize_config_dir

    register_configs()
    check_overrides(overrides)
    try:
        with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
            return compose(config_name="config", overrides=overrides)
    except Exception as exc:
        raise _explain(exc, overrides) from None


def to_run_config(cfg: DictConfig) -> tuple[RunConfig, dict[str, Any]]:
    """The typed config and its resolved plain form (for the manifest), checked.

    The resolved form names ``robot`` only for a Mantis other than the six-legged one: a
    six-legged run's manifest is the one it had before the leg count was a key, and a manifest
    without ``robot`` is six-legged (``run_config_from_dict``). Likewise it names ``viewer`` only
    for a run watched live (how a run is watched changes nothing of it), and ``damage`` only for
    a run whose leg fails mid-way, so that the runs made before damage was a key keep their
    identity.
    """
    try:
        resolved = OmegaConf.to_container(cfg, resolve=True, enum_to_str=True)
        run_cfg = OmegaConf.to_object(cfg)
    except Exception as exc:
        raise _explain(exc, []) from None
    check_run_config(run_cfg)
    if run_cfg.robot.legs == SIX_LEGS:
        resolved.pop("robot", None)
    if run_cfg.viewer is Viewer.none:
        resolved.pop("viewer", None)
    if str(run_cfg.damage.leg) == "none":
        resolved.pop("damage", None)
    return run_cfg, resolved


def check_out_dir(out: str) -> Path:
    """The run folder, made if needed; UsageError if it cannot be written."""
    from hexapod_ga.runfolder.atomic import check_writable

    path = Path(out)
    try:
        check_writable(path)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise UsageError(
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
