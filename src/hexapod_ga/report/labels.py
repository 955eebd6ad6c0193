"""Names, order and colours of engines, fitnesses, strategies and conditions in every figure and
table.

A condition is the ``ablate`` value of a run: ``"none"`` or the index of the disabled leg as a
string, ``"0"`` to ``"5"`` on six legs. Legs are named by
``hexapod_ga.config.robot.Mantis.leg_label`` only, of the robot with the setting's leg count.
Engines
are ``hexapod_ga.config.settings.Engine`` values, PyBullet (the reference) first; fitnesses are
``hexapod_ga.config.settings.FitnessName`` values, the paper's first.

A *setting* is one summary's place on the sweep's axes other than strategy, condition and seed:
its engine, its fitness, its robot's leg count and the leg that fails mid-run
(:data:`SETTING_AXES`; a summary, a run's manifest or a gait row that names no leg count is of
the six-legged Mantis, one that names no damage has none). The report compares the strategies
under each setting side by side when the sweep has more than one.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

from hexapod_ga.config import choices, robot
from hexapod_ga.config import damage as damages
from hexapod_ga.evolve.strategies import STRATEGIES as _REGISTRY

ENGINES: tuple[str, ...] = choices.ENGINES
ENGINE_NAMES: dict[str, str] = {"pybullet": "PyBullet", "mujoco": "MuJoCo"}
FITNESSES: tuple[str, ...] = choices.FITNESSES
FITNESS_NAMES: dict[str, str] = {"paper": "paper fitness", "walking": "walking fitness"}
# The axes of a setting, in the order the report sorts and names them, with their canonical
# order, their labels, and their plural in file names (engines-final-best, fitnesses-...).
SETTING_AXES: tuple[str, ...] = ("engine", "fitness", "legs", "damage")
LEG_COUNTS: tuple[str, ...] = tuple(str(legs) for legs in choices.LEG_COUNTS)
SIX_LEGS = str(robot.SIX_LEGS)  # the leg count of a summary or a row that names none
AXIS_ORDER: dict[str, tuple[str, ...]] = {
    "engine": ENGINES,
    "fitness": FITNESSES,
    "legs": LEG_COUNTS,
    "damage": (damages.NONE,),  # then every damage, in the order of its text
}
AXIS_PLURALS: dict[str, str] = {
    "engine": "engines",
    "fitness": "fitnesses",
    "legs": "legs",
    "damage": "damages",
}
# An axis as a noun in "under each engine", "at each leg count".
AXIS_NOUNS: dict[str, str] = {
    "engine": "engine",
    "fitness": "fitness",
    "legs": "leg count",
    "damage": "damage",
}
# The value of an axis that a setting's label leaves out: six legs, no damage.
AXIS_DEFAULTS: dict[str, str] = {"legs": SIX_LEGS, "damage": damages.NONE}
# Every registered strategy, in its report order (hexapod_ga.evolve.strategies).
STRATEGIES: tuple[str, ...] = tuple(_REGISTRY)
# The x axis of every curve: strategies with generations of different sizes line up.
GENERATIONS_AXIS = "effective generation (50 evaluations)"
CONDITIONS: tuple[str, ...] = choices.CONDITIONS

# Fixed per strategy, whichever strategies a figure shows: each strategy's own colour.
STRATEGY_COLOURS: dict[str, str] = {name: cls.colour for name, cls in _REGISTRY.items()}


def engine_label(engine: str) -> str:
    """``"PyBullet"`` or ``"MuJoCo"``: the engine as its makers write it."""
    return ENGINE_NAMES.get(engine, engine)


def fitness_label(fitness: str) -> str:
    """``"paper fitness"`` or ``"walking fitness"``."""
    return FITNESS_NAMES.get(fitness, f"{fitness} fitness")


def legs_label(legs: str) -> str:
    """``"8 legs"``."""
    return f"{legs} legs"


def damage_label(text: str, legs: int | str = robot.SIX_LEGS) -> str:
    """``"leg 1 (RM) locked at evaluation 600"`` (of ``"1@600"``), or ``"no damage"``."""
    damage = damages.parse(text)
    if damage is None:
        return "no damage"
    leg = robot.mantis(int(legs)).leg_label(damage.leg)
    return f"{leg} {damage.mode} at evaluation {damage.at:,}"


def axis_label(axis: str, value: str) -> str:
    """One axis of a setting as the report writes it: ``"MuJoCo"``, ``"walking fitness"``,
    ``"8 legs"``, ``"leg 1 (RM) locked at evaluation 600"``."""
    labels = {
        "engine": engine_label,
        "fitness": fitness_label,
        "legs": legs_label,
        "damage": damage_label,
    }
    return labels[axis](value)


def legs_of(meta: dict[str, Any]) -> str:
    """The leg count of a summary's ``meta.json`` or a run's row, ``"6"`` where it names none."""
    legs = meta.get("legs", SIX_LEGS)
    return SIX_LEGS if legs is None or legs != legs else str(int(legs))  # NaN: a six-legged row


def damage_of(meta: dict[str, Any]) -> str:
    """The leg a summary's runs lose mid-run, as text (``"1@600"``), ``"none"`` where its
    ``meta.json`` names none; a gait row's or a setting's ``damage`` is that text already."""
    value = meta.get("damage")
    if isinstance(value, str):
        damage = damages.parse(value)
        return damages.NONE if damage is None else damage.text
    return damages.text_of(None if value != value else value)  # NaN: an undamaged row


def setting(meta: dict[str, Any]) -> tuple[str, ...]:
    """A summary's setting, ``(engine, fitness, legs, damage)``, from its ``meta.json``."""
    return (str(meta["engine"]), str(meta["fitness"]), legs_of(meta), damage_of(meta))


def setting_folder(meta: dict[str, Any]) -> tuple[str, ...]:
    """The folders of a setting's figures: ``("pybullet", "paper")``, with ``"legs-8"`` after
    them for a robot other than the six-legged one and ``"damage-1-locked-at-600"`` after
    those for a damage (a six-legged, undamaged setting's figures keep their folders)."""
    legs = legs_of(meta)
    damage = damages.parse(damage_of(meta))
    return (
        (str(meta["engine"]), str(meta["fitness"]))
        + (() if legs == SIX_LEGS else (f"legs-{legs}",))
        + (() if damage is None else (damage.folder.lstrip("/"),))
    )


def setting_rank(values: tuple[str, ...]) -> tuple[int | str, ...]:
    """Sort key of a setting: PyBullet before MuJoCo, then the paper's fitness first, fewer
    legs first, no damage before a damage (damages in the order of their text)."""
    ranks: list[int | str] = [
        AXIS_ORDER[axis].index(v) if v in AXIS_ORDER[axis] else len(AXIS_ORDER[axis])
        for axis, v in zip(SETTING_AXES, values, strict=True)
    ]
    return (*ranks, values[SETTING_AXES.index("damage")])


def varying_axes(metas: Iterable[dict[str, Any]]) -> list[str]:
    """The setting axes on which the summaries differ (none for one summary)."""
    settings = {setting(meta) for meta in metas}
    return [axis for i, axis in enumerate(SETTING_AXES) if len({s[i] for s in settings}) > 1]


def setting_label(meta: dict[str, Any], axes: Iterable[str] | None = None) -> str:
    """``"PyBullet, walking fitness"`` (``"PyBullet, walking fitness, 8 legs"`` for a robot other
    than the six-legged Mantis, ``", leg 1 (RM) locked at evaluation 600"`` after it for a
    damage), or only the named axes (``"walking fitness"``)."""
    values = dict(zip(SETTING_AXES, setting(meta), strict=True))
    if axes is None:
        axes = [axis for axis in SETTING_AXES if values[axis] != AXIS_DEFAULTS.get(axis)]
    parts = [
        damage_label(values[axis], values["legs"])
        if axis == "damage"
        else axis_label(axis, values[axis])
        for axis in axes
    ]
    return ", ".join(parts)


def condition_label(
    ablate: str, legs: int | str = robot.SIX_LEGS, damage: str = damages.NONE
) -> str:
    """``"all legs working"`` or ``"leg 2 (RA) disabled"`` (on the Mantis with ``legs`` legs);
    in a setting whose runs lose a leg mid-run (``damage``, ``"1@600"``), all legs work only
    until then: ``"all legs working to evaluation 600"``."""
    if ablate == "none":
        failing = damages.parse(damage)
        return "all legs working" + ("" if failing is None else f" to evaluation {failing.at}")
    return f"{robot.mantis(int(legs)).leg_label(int(ablate))} disabled"


def condition_of(meta: dict[str, Any], ablate: str) -> str:
    """The label of condition ``ablate`` in the setting of a summary's ``meta.json`` (or of a
    row with its ``legs`` and ``damage``): :func:`condition_label` with its legs and damage."""
    return condition_label(ablate, legs_of(meta), damage_of(meta))


def ordered(values: Iterable[str], order: tuple[str, ...]) -> list[str]:
    """The distinct ``values`` in the canonical ``order`` (unknown values last, sorted)."""
    present = set(values)
    known = [v for v in order if v in present]
    return known + sorted(present - set(order))


def seeds_text(seeds: list[int]) -> str:
    """``"10 seeds (0-9)"``, ``"2 seeds (0, 1)"`` or ``"3 seeds (0, 4, 7)"``."""
    seeds = sorted(seeds)
    n = len(seeds)
    noun = "seed" if n == 1 else "seeds"
    if n > 2 and seeds == list(range(seeds[0], seeds[0] + n)):
        return f"{n} {noun} ({seeds[0]}-{seeds[-1]})"
    return f"{n} {noun} ({', '.join(str(s) for s in seeds)})"


def provenance_fields(meta: dict[str, Any], with_legs: bool = False) -> list[str]:
    """The fields of a summary's provenance: engine, fitness, scale, seeds, budget, window, and
    the leg count where it is not six (or ``with_legs``)."""
    return list(_provenance_parts(meta, with_legs).values())


def _provenance_parts(meta: dict[str, Any], with_legs: bool) -> dict[str, str]:
    """:func:`provenance_fields` by what each says (the setting axes' names among them)."""
    parts = {
        "engine": f"engine {meta['engine']}",
        "fitness": f"fitness {meta['fitness']}",
        "scale": f"scale {meta['scale']}",
        "seeds": seeds_text(meta["seeds"]),
        "budget": f"budget {meta['budget']:,} evaluations per run",
        "window": f"window {meta['window']:g} s",
    }
    if with_legs or legs_of(meta) != SIX_LEGS:
        parts["legs"] = legs_label(legs_of(meta))
    if damage_of(meta) != damages.NONE:
        parts["damage"] = damage_label(damage_of(meta), legs_of(meta))
    return parts


def provenance(meta: dict[str, Any]) -> str:
    """The line every figure and the table carry: engine, fitness, scale, seeds, budget, window."""
    return ", ".join(provenance_fields(meta))


def provenance_groups(metas: Sequence[dict[str, Any]]) -> list[list[str]]:
    """The provenance of settings drawn in one figure: the fields they share, once, then each
    setting's own fields (the leg count named for each where the leg counts differ)."""
    with_legs = len({legs_of(meta) for meta in metas}) > 1
    fields = [provenance_fields(meta, with_legs) for meta in metas]
    shared = [field for field in fields[0] if all(field in other for other in fields[1:])]
    own = [[field for field in setting if field not in shared] for setting in fields]
    return [shared, *(group for group in own if group)]


def provenance_sentence(metas: Sequence[dict[str, Any]]) -> str:
    """The tables' provenance, in LaTeX, one sentence: the fields the settings share, once;
    then, for a setting with fields of its own besides the axes its block is named by (a leg
    count's budget), ``{its name}: {those fields}``. For one setting, :func:`provenance`."""
    axes = varying_axes(metas)
    parts = [_provenance_parts(meta, "legs" in axes) for meta in metas]
    shared = [field for field in parts[0].values() if all(field in p.values() for p in parts)]
    text = ", ".join(shared)
    for meta, setting in zip(metas, parts, strict=True):
        own = [f for kind, f in setting.items() if f not in shared and kind not in axes]
        if own:
            text += f"; {setting_label(meta, axes)}: {', '.join(own)}"
    text = text.replace("-", "--")
    return f"{text[0].upper()}{text[1:]}."


def untested_note(tables) -> str:
    """The LaTeX tables' sentence on their untested comparisons (``--`` in the p column): why,
    by the reasons in the tables' ``untested`` columns; empty when every comparison was tested."""
    reasons = {why for table in tables for why in table.get("untested", ()) if why}
    if not reasons:
        return ""
    return (
        " $p_\\mathrm{Holm}$ --: not tested, "
        + " or ".join(sorted(reasons))
        + " (no outcome of that many seeds could give $p_\\mathrm{Holm} < 0.05$, or the values "
        "are all tied)."
    )


def p_value_text(p: float) -> str:
    """A p-value as the report shows it: ``0.032``, ``<0.001``, or ``--`` where no test was done."""
    if not math.isfinite(p):
        return "--"
    return "<0.001" if p < 0.001 else f"{p:.3f}"
