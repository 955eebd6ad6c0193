"""The sweep's config checked: ``conf/sweep.yaml`` under Snakemake's ``--config``, as a ``Sweep``.

Every mistake raises one ``usage.UsageError`` naming the key, the value and what is allowed; the
workflow prints it as ``snakemake: error: ...`` and exits 2 before it plans a job. The checks
run in this order, so that a config's first mistake is the one said:

======================  =========================================================================
key                     allowed
======================  =========================================================================
``robustness``          true or false (``--config robustness=false`` comes as a string)
``seeds``               conf/sweep.yaml's count per scale, or a piece's distinct seeds >= 0
``pieces``              folders, each holding a piece's summaries (``data/summary/...``)
``engine``              a name of ``choices.ENGINES``, or a list of distinct ones
``fitness``             a name of ``choices.FITNESSES``, or a list of distinct ones
``legs``                a count of ``choices.LEG_COUNTS``, or a list of distinct ones
``damage``              ``none`` or ``LEG@EVALUATION[:MODE]`` (``hexapod_ga.config.damage``), or
                        a list of distinct ones, each leg one of some configured Mantis
``recovery_baseline``   "", or a summary folder of curves, finals and meta (``BASELINE_FILES``)
(every key)             the sweep's schema (``workflow/schemas/sweep.schema.yaml``)
``strategies``          the strategies' registry's names (the caller passes them)
``conditions``          ``choices.CONDITIONS``, each a leg of some configured Mantis
``scale``               ``choices.SCALES`` (a file of ``conf/scale/``), with a count of seeds
======================  =========================================================================

Snakemake passes ``--config`` values as YAML: numbers, or strings where a list is quoted.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from hexapod_ga.config import choices
from hexapod_ga.config import damage as damages
from hexapod_ga.config.settings import RUN_DIR, SIX_LEGS, legs_folder
from hexapod_ga.config.usage import UsageError, shown


class SweepError(UsageError):
    """A sweep's mistake whose line names a second key that the value does not go with:
    ``conditions=[none,5] is not allowed with legs=4: none or a leg index 0-3 (...)``."""

    def __init__(self, key: str, value: Any, allowed: str, besides: str) -> None:
        super().__init__(key, value, allowed)
        self.besides = besides
        self.args = (f"{key}={shown(value)} is not allowed with {besides}: {allowed}",)


@dataclass(frozen=True)
class Sweep:
    """A checked sweep: which runs the workflow makes.

    Attributes:
        engines, fitnesses: the sweep's, in the package's order (PyBullet, the reference,
            first; the paper's fitness first) however they were listed: the report draws and
            tabulates them so.
        legs: the leg counts, fewest first.
        scale: the Hydra scale of every run.
        strategies, conditions: as configured.
        robustness: whether every best gait is tested after its evolution.
        seeds: a piece's seeds (a tuple), or conf/sweep.yaml's count for each scale.
        pieces: the folders of the pieces to join instead of running; none by default.
        damages: the legs that fail mid-run, as text (``"none"``, ``"1@600"``): "none" first.
            A damage is a setting of its own (its runs' summaries, figures and tables apart
            from the undamaged runs', which are its twins).
        recovery_baseline: a summary folder of runs with the damaged leg disabled from the
            start, the recovery table's baselines where the sweep's own runs have none; or "".
    """

    engines: tuple[str, ...]
    fitnesses: tuple[str, ...]
    legs: tuple[int, ...]
    scale: str
    strategies: tuple[str, ...]
    conditions: tuple[str, ...]
    robustness: bool
    seeds: tuple[int, ...] | Mapping[str, int]
    pieces: tuple[str, ...] = ()
    damages: tuple[str, ...] = (damages.NONE,)
    recovery_baseline: str = ""

    def seeds_of(self, scale: str) -> list[int]:
        """The seeds of a scale's runs: a piece's, or 0 .. n-1 for the scale."""
        if isinstance(self.seeds, tuple):
            return sorted(self.seeds)
        return list(range(self.seeds[scale]))

    def conditions_of(self, legs: int, damage: str = "") -> list[str]:
        """The configured conditions the Mantis with ``legs`` legs has: "none" and its legs
        (leg 5 disabled is a condition of six and eight legs, not of four); with a damage (its
        folder segment), all but the failing leg, which cannot be disabled from the start."""
        return swept_conditions(self.conditions, legs, damages.of_folder(damage))

    def damages_of(self, legs: int) -> list[str]:
        """The folder segments of the configured damages the Mantis with ``legs`` legs can
        have: "" (none) and each damage of one of its legs."""
        parsed = [damages.parse(text) for text in self.damages]
        return [d.folder if d else "" for d in parsed if d is None or d.leg < legs]

    def settings(self) -> list[dict[str, str]]:
        """Every setting of the sweep (its wildcards engine, fitness, scale, legs, the leg
        count's folder, and damage, the damage's), engine by engine, each with its fitnesses,
        each with its leg counts, each with its damages (none first): the order of the
        report's inputs."""
        return [
            {
                "engine": engine,
                "fitness": fitness,
                "scale": self.scale,
                "legs": legs_folder(n),
                "damage": damage,
            }
            for engine in self.engines
            for fitness in self.fitnesses
            for n in self.legs
            for damage in self.damages_of(n)
        ]

    def run_folders(
        self, engine: str, fitness: str, scale: str, legs: str, damage: str = ""
    ) -> list[str]:
        """Every run folder of a setting (``legs`` is the leg count's folder, ``damage`` the
        damage's): strategy by strategy, each with its conditions, each with its seeds."""
        return [
            RUN_DIR.format(
                engine=engine,
                fitness=fitness,
                scale=scale,
                legs=legs,
                strategy=strategy,
                ablate=ablate,
                damage=damage,
                seed=seed,
            )
            for strategy in self.strategies
            for ablate in self.conditions_of(legs_of_folder(legs), damage)
            for seed in self.seeds_of(scale)
        ]


def swept_conditions(
    conditions: Sequence[str], legs: int, failing: damages.Damage | None = None
) -> list[str]:
    """The conditions of ``conditions`` a run of the Mantis with ``legs`` legs can have: "none"
    and its legs, but the leg that fails mid-run (``failing``), which cannot be disabled from
    the start."""
    return [
        c
        for c in conditions
        if c == "none" or (int(c) < legs and (failing is None or int(c) != failing.leg))
    ]


def legs_of_folder(folder: str) -> int:
    """The leg count of a ``legs`` wildcard's value: 6 for "", 8 for "/legs-8"."""
    return next(n for n in choices.LEG_COUNTS if legs_folder(n) == folder)


def read_sweep(config: Mapping[str, Any], schema: Path, strategies: Sequence[str]) -> Sweep:
    """The sweep of Snakemake's ``config``, checked against its ``schema`` file and the
    package's names (the strategies' are the registry's).

    Raises:
        UsageError: the config's first mistake, in the order of the module's table.
    """
    checked = dict(config)
    checked["robustness"] = switch("robustness", config.get("robustness", True))
    checked["seeds"] = seed_list(config.get("seeds"))
    checked["pieces"] = piece_folders(config.get("pieces"))
    checked["engine"] = axis_list("engine", config.get("engine"), choices.ENGINES)
    checked["fitness"] = axis_list("fitness", config.get("fitness"), choices.FITNESSES)
    checked["legs"] = legs_list(config.get("legs", SIX_LEGS))
    checked["damage"] = damage_list(config.get("damage", damages.NONE))
    checked["recovery_baseline"] = baseline_folder(config.get("recovery_baseline"))
    check_schema(checked, schema)
    names_in("strategies", checked["strategies"], strategies)
    names_in("conditions", checked["conditions"], choices.CONDITIONS)
    names_in("scale", checked["scale"], choices.SCALES)
    seeds = checked["seeds"]
    if isinstance(seeds, dict) and checked["scale"] not in seeds:
        raise UsageError(
            "seeds",
            seeds,
            f"a count for the scale {checked['scale']} (conf/sweep.yaml's seeds), or a list of "
            "seeds such as seeds=[0,1]",
        )
    legs = sorted(checked["legs"])
    check_conditions(checked["conditions"], legs)
    check_damage_legs(checked["damage"], legs)
    return Sweep(
        engines=tuple(name for name in choices.ENGINES if name in checked["engine"]),
        fitnesses=tuple(name for name in choices.FITNESSES if name in checked["fitness"]),
        legs=tuple(legs),
        scale=checked["scale"],
        strategies=tuple(checked["strategies"]),
        conditions=tuple(checked["conditions"]),
        robustness=checked["robustness"],
        seeds=tuple(seeds) if isinstance(seeds, list) else dict(seeds),
        pieces=tuple(checked["pieces"]),
        damages=tuple(checked["damage"]),
        recovery_baseline=checked["recovery_baseline"],
    )


def check_schema(config: Mapping[str, Any], schema_path: Path) -> None:
    """The config against the sweep's schema: its first error as one line naming the key, its
    value and what is allowed (the key's choices, or its description in the schema)."""
    schema = yaml.safe_load(Path(schema_path).read_text())
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(config), key=str)
    if not errors:
        return
    error = jsonschema.exceptions.best_match(errors)
    keys = list(schema["properties"])
    if error.absolute_path:
        key = str(error.absolute_path[0])
    elif error.validator == "additionalProperties":
        unknown = sorted(set(config) - set(keys))[0]
        raise UsageError(unknown, config[unknown], f"the sweep's keys are {', '.join(keys)}")
    elif error.validator == "required":
        key = next(k for k in schema["required"] if k not in config)
    else:
        raise UsageError("conf/sweep.yaml", "", error.message)
    described = " ".join(schema["properties"][key]["description"].split())
    named = error.schema.get("enum") if error.absolute_path else None
    allowed = f"one of {', '.join(map(str, named))}" if named else described
    raise UsageError(key, config.get(key), allowed if key in config else f"{allowed} (required)")


def axis_list(key: str, value: Any, allowed: Sequence[str]) -> list[str]:
    """A name-or-list sweep axis (``engine``, ``fitness``) as a list of names: one name, or a
    list of distinct ones, each allowed; before the schema's longer report (which, for a
    name-or-list, could only say "not valid under any of the given schemas")."""
    names = [value] if isinstance(value, str) else value
    if (
        not isinstance(names, list)
        or not names
        or len(set(names)) != len(names)
        or any(name not in allowed for name in names)
    ):
        raise UsageError(key, value, one_or_distinct(key, allowed))
    return names


def legs_list(value: Any) -> list[int]:
    """The ``legs`` axis as a list of leg counts: one count (legs=8) or a list of distinct ones
    (legs=[4,6,8]), each a Mantis the robot module builds."""
    counts = value if isinstance(value, list) else [value]
    text = [str(count).strip() for count in counts]
    allowed = [str(n) for n in choices.LEG_COUNTS]
    if not text or len(set(text)) != len(text) or any(t not in allowed for t in text):
        raise UsageError("legs", value, one_or_distinct("legs", allowed))
    return [int(t) for t in text]


def damage_list(value: Any) -> list[str]:
    """The ``damage`` axis as a list of texts, "none" first, each as
    ``hexapod_ga.config.damage`` writes it (``1@600``; ``1@600:locked`` is the same damage):
    one (``damage=1@600``) or a list of distinct ones (``damage=[none,1@600]``)."""
    items = value if isinstance(value, list) else [value]
    allowed = f"{damages.ALLOWED}; or a list of distinct ones such as damage=[none,1@600]"
    try:
        parsed = [damages.parse(item) for item in items]
    except ValueError:
        raise UsageError("damage", value, allowed) from None
    texts = [d.text if d else damages.NONE for d in parsed]
    if not texts or len(set(texts)) != len(texts):
        raise UsageError("damage", value, allowed)
    return sorted(texts, key=lambda text: text != damages.NONE)


def one_or_distinct(key: str, allowed: Sequence[str]) -> str:
    """What a name-or-list axis allows: ``4 or 6 or 8, or a list of distinct ones such as
    legs=[4,6,8]``."""
    return f"{' or '.join(allowed)}, or a list of distinct ones such as {key}=[{','.join(allowed)}]"


def switch(key: str, value: Any) -> bool:
    """A yes/no key: true or false in conf/sweep.yaml, and ``--config key=false`` (which
    Snakemake passes as a string) on the command line."""
    if isinstance(value, bool):
        return value
    if isinstance(value, str) and value.lower() in ("true", "false"):
        return value.lower() == "true"
    raise UsageError(key, value, "true or false")


def seed_list(value: Any) -> list[int] | dict[str, Any]:
    """The ``seeds`` key: conf/sweep.yaml's count per scale, as it is (the schema checks it);
    or a piece's list of seeds (``--config 'seeds=[0,1]'``, which Snakemake may pass as
    strings) as distinct integers >= 0."""
    if isinstance(value, dict):
        return value
    items = value if isinstance(value, list) else [value]
    text = [str(item) for item in items]
    if not text or not all(t.isdigit() for t in text) or len(set(map(int, text))) != len(text):
        raise UsageError(
            "seeds",
            text if isinstance(value, list) else value,
            "a list of distinct seeds >= 0, such as seeds=[0,1] (or, in conf/sweep.yaml, a count "
            "for each scale)",
        )
    return [int(t) for t in text]


def piece_folders(value: Any) -> list[str]:
    """The ``pieces`` key: the folders of a sweep's pieces, each holding its summaries
    (``data/summary/...``), relative to Snakemake's working folder; none by default."""
    folders = [] if value in (None, "", []) else value if isinstance(value, list) else [value]
    for folder in folders:
        if not os.path.isdir(str(folder)):
            raise UsageError(
                "pieces",
                folder,
                "each piece is a folder holding a piece's summaries (data/summary/...), such as "
                "pieces=[docs/results/window/pieces/seeds-0]",
            )
    return [str(folder).rstrip("/") for folder in folders]


# What a summary folder holds that the recovery table reads of its baselines
BASELINE_FILES = ("curves.parquet", "finals.parquet", "meta.json")


def baseline_folder(value: Any) -> str:
    """The ``recovery_baseline`` key: a summary folder (``data/summary/...``) of runs with the
    damaged leg disabled from the start, or "" (none: the default)."""
    if value in (None, ""):
        return ""
    folder = str(value).rstrip("/")
    if not all(os.path.isfile(os.path.join(folder, name)) for name in BASELINE_FILES):
        raise UsageError(
            "recovery_baseline",
            value,
            f"a summary folder holding {', '.join(BASELINE_FILES)}, such as "
            "recovery_baseline=docs/results/window/data/summary/pybullet/walking/window",
        )
    return folder


def names_in(key: str, given: Any, allowed: Sequence[str]) -> None:
    """Every name of a key (one name, or a list) is allowed: one line naming the key, the value
    as given and the allowed names where one is not."""
    for value in given if isinstance(given, list) else [given]:
        if value not in allowed:
            raise UsageError(key, given, f"one of {', '.join(allowed) or '(none)'}")


def check_conditions(conditions: Sequence[str], legs: Sequence[int]) -> None:
    """Every condition is a leg of some configured Mantis (leg 7 disabled needs eight legs)."""
    for condition in conditions:
        if condition != "none" and int(condition) >= max(legs):
            raise SweepError(
                "conditions",
                conditions,
                f"none or a leg index 0-{max(legs) - 1} (leg {condition} is a leg of no "
                "configured Mantis)",
                besides=f"legs={shown(list(legs) if len(legs) > 1 else legs[0])}",
            )


def check_damage_legs(texts: Sequence[str], legs: Sequence[int]) -> None:
    """Every damage fails a leg of some configured Mantis (leg 7 fails only on eight legs)."""
    for text in texts:
        damage = damages.parse(text)
        if damage is not None and damage.leg >= max(legs):
            raise SweepError(
                "damage",
                list(texts),
                f"a leg index 0-{max(legs) - 1} (leg {damage.leg} is a leg of no configured "
                "Mantis)",
                besides=f"legs={shown(list(legs) if len(legs) > 1 else legs[0])}",
            )
