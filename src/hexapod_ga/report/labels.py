"""Names, order and colours of engines, fitnesses, strategies and conditions in every figure and
table.

A condition is the ``ablate`` value of a run: ``"none"`` or the index of the disabled leg as a
string, ``"0"`` to ``"5"``. Legs are named by :func:`hexapod_ga.config.robot.leg_label` only.
Engines
are ``hexapod_ga.config.settings.Engine`` values, PyBullet (the reference) first; fitnesses are
``hexapod_ga.config.settings.FitnessName`` values, the paper's first.

A *setting* is one summary's place on the sweep's axes other than strategy, condition and seed:
its engine and its fitness (:data:`SETTING_AXES`). The report compares the strategies under each
setting side by side when the sweep has more than one.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from hexapod_ga.config import choices, robot
from hexapod_ga.evolve.strategies import STRATEGIES as _REGISTRY

ENGINES: tuple[str, ...] = choices.ENGINES
ENGINE_NAMES: dict[str, str] = {"pybullet": "PyBullet", "mujoco": "MuJoCo"}
FITNESSES: tuple[str, ...] = choices.FITNESSES
FITNESS_NAMES: dict[str, str] = {"paper": "paper fitness", "walking": "walking fitness"}
# The axes of a setting, in the order the report sorts and names them, with their canonical
# order, their labels, and their plural in file names (engines-final-best, fitnesses-...).
SETTING_AXES: tuple[str, ...] = ("engine", "fitness")
AXIS_ORDER: dict[str, tuple[str, ...]] = {"engine": ENGINES, "fitness": FITNESSES}
AXIS_PLURALS: dict[str, str] = {"engine": "engines", "fitness": "fitnesses"}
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


def axis_label(axis: str, value: str) -> str:
    """One axis of a setting as the report writes it: ``"MuJoCo"``, ``"walking fitness"``."""
    return {"engine": engine_label, "fitness": fitness_label}[axis](value)


def setting(meta: dict[str, Any]) -> tuple[str, ...]:
    """A summary's setting, ``(engine, fitness)``, from its ``meta.json``."""
    return tuple(str(meta[axis]) for axis in SETTING_AXES)


def setting_rank(values: tuple[str, ...]) -> tuple[int, ...]:
    """Sort key of a setting: PyBullet before MuJoCo, then the paper's fitness first."""
    return tuple(
        AXIS_ORDER[axis].index(v) if v in AXIS_ORDER[axis] else len(AXIS_ORDER[axis])
        for axis, v in zip(SETTING_AXES, values, strict=True)
    )


def varying_axes(metas: Iterable[dict[str, Any]]) -> list[str]:
    """The setting axes on which the summaries differ (none for one summary)."""
    settings = {setting(meta) for meta in metas}
    return [axis for i, axis in enumerate(SETTING_AXES) if len({s[i] for s in settings}) > 1]


def setting_label(meta: dict[str, Any], axes: Iterable[str] = SETTING_AXES) -> str:
    """``"PyBullet, walking fitness"``, or only the named axes (``"walking fitness"``)."""
    return ", ".join(axis_label(axis, str(meta[axis])) for axis in axes)


def condition_label(ablate: str) -> str:
    """``"all legs working"`` or ``"leg 2 (RA) disabled"``."""
    if ablate == "none":
        return "all legs working"
    return f"{robot.leg_label(int(ablate))} disabled"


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


def provenance(meta: dict[str, Any]) -> str:
    """The line every figure and the table carry: engine, fitness, scale, seeds, budget, window."""
    return (
        f"engine {meta['engine']}, fitness {meta['fitness']}, scale {meta['scale']}, "
        f"{seeds_text(meta['seeds'])}, "
        f"budget {meta['budget']:,} evaluations per run, window {meta['window']:g} s"
    )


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
