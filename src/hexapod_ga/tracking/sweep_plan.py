"""The runs a Snakemake sweep plans, from its config: which run folders it will fill.

The sweep's config is ``conf/sweep.yaml`` (Snakemake's, not Hydra's), with ``--config
KEY=VALUE`` overrides as Snakemake takes them (each value read as YAML). Its runs are every
engine x fitness x leg count x damage x strategy x condition (those the robot has: leg 5 is not
a leg of four; with a damage, not its failing leg) x seed at its scale, each in
``data/runs/...`` (``hexapod_ga.runfolder.layout.RUN_DIR``) of the sweep's working folder, as
``workflow/rules/common.smk`` plans them; the workflow itself checks a config before it runs,
this module only lists.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from hexapod_ga.config import choices
from hexapod_ga.config import damage as damages
from hexapod_ga.config.settings import SIX_LEGS, legs_folder
from hexapod_ga.config.sweep.checks import swept_conditions
from hexapod_ga.config.usage import UsageError, shown
from hexapod_ga.runfolder import layout

SWEEP_CONFIG = choices.CONF_DIR / "sweep.yaml"
AXES = ("engine", "fitness", "legs", "scale", "strategies", "conditions", "seeds")


def sweep_config(path: Path = SWEEP_CONFIG, overrides: list[str] = ()) -> dict[str, Any]:
    """A sweep's config: the YAML file, then each ``KEY=VALUE`` override (YAML values).

    Raises:
        UsageError: the file is not a sweep's config, or an override is not ``KEY=VALUE``.
    """
    try:
        config = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise UsageError("--sweep", path, f"a sweep's config, YAML ({exc})") from None
    if not isinstance(config, dict):
        raise UsageError(
            "--sweep", path, "a sweep's config: a YAML mapping such as conf/sweep.yaml"
        )
    for override in overrides:
        key, equals, value = override.partition("=")
        if not equals or not key:
            raise UsageError("--config", override, "KEY=VALUE, as snakemake --config takes it")
        config[key] = yaml.safe_load(value) if value else None
    return config


def sweep_damages(value: Any) -> list[damages.Damage | None]:
    """The sweep's damages (``none``, ``1@600`` or a list), None for no damage.

    Raises:
        UsageError: a damage the workflow would refuse.
    """
    try:
        return [damages.parse(text) for text in (value if isinstance(value, list) else [value])]
    except ValueError:
        raise UsageError("damage", shown(value), damages.ALLOWED) from None


def sweep_seeds(seeds: Any, scale: str) -> list[int]:
    """A piece's seeds (a list), or 0 .. n-1 for the scale (conf/sweep.yaml's count)."""
    if isinstance(seeds, dict):
        return list(range(int(seeds[scale])))
    return sorted(int(seed) for seed in (seeds if isinstance(seeds, list) else [seeds]))


def planned_runs(config: dict[str, Any]) -> list[str]:
    """Every run folder a sweep's config plans, relative to its working folder.

    Raises:
        UsageError: an axis that is missing or holds a name the package does not know.
    """
    axes = {key: _axis(config, key) for key in ("engine", "fitness", "legs")}
    scale = config.get("scale")
    if scale not in choices.SCALES:
        raise UsageError("scale", scale, "one of " + ", ".join(choices.SCALES))
    try:
        seeds = sweep_seeds(config.get("seeds"), scale)
        strategies = [str(name) for name in config["strategies"]]
        conditions = [str(name) for name in config["conditions"]]
        failing = sweep_damages(config.get("damage", damages.NONE))
    except (KeyError, TypeError, ValueError):
        raise UsageError(
            "seeds",
            shown(config.get("seeds")),
            "seeds, strategies and conditions as in conf/sweep.yaml",
        ) from None
    return [
        layout.RUN_DIR.format(
            engine=engine,
            fitness=fitness,
            scale=scale,
            legs=legs_folder(legs),
            strategy=strategy,
            ablate=ablate,
            damage="" if damage is None else damage.folder,
            seed=seed,
        )
        for engine in axes["engine"]
        for fitness in axes["fitness"]
        for legs in sorted(axes["legs"])
        for damage in failing
        if damage is None or damage.leg < legs
        for strategy in strategies
        for ablate in swept_conditions(conditions, legs, damage)
        for seed in seeds
    ]


def _axis(config: dict[str, Any], key: str) -> list[Any]:
    allowed = {"engine": choices.ENGINES, "fitness": choices.FITNESSES, "legs": choices.LEG_COUNTS}
    value = config.get(key, SIX_LEGS if key == "legs" else None)
    names = value if isinstance(value, list) else [value]
    if key == "legs":
        names = [int(n) if str(n).isdigit() else n for n in names]
    if not names or any(name not in allowed[key] for name in names):
        listed = ", ".join(map(str, allowed[key]))
        raise UsageError(key, shown(value), f"one of {listed}, or a list of them")
    return names
