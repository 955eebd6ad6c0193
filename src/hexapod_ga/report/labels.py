"""Names, order and colours of engines, strategies and conditions in every figure and table.

A condition is the ``ablate`` value of a run: ``"none"`` or the index of the disabled leg as a
string, ``"0"`` to ``"5"``. Legs are named by :func:`hexapod_ga.robot.leg_label` only. Engines
are ``hexapod_ga.config.Engine`` values, PyBullet (the reference) first.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from hexapod_ga import robot
from hexapod_ga.config import Engine

ENGINES: tuple[str, ...] = tuple(engine.value for engine in Engine)
ENGINE_NAMES: dict[str, str] = {"pybullet": "PyBullet", "mujoco": "MuJoCo"}
STRATEGIES: tuple[str, ...] = ("decentralized", "coev", "centralized")
CONDITIONS: tuple[str, ...] = ("none", *(str(leg) for leg in range(robot.N_LEGS)))

# Fixed per strategy (seaborn's colour-blind palette), whichever strategies a figure shows.
STRATEGY_COLOURS: dict[str, str] = {
    "decentralized": "#0173b2",
    "coev": "#de8f05",
    "centralized": "#029e73",
}
STRATEGY_DESCRIPTIONS: dict[str, str] = {
    "decentralized": "decentralized GA (one population per leg)",
    "coev": "cooperative coevolution",
    "centralized": "centralized GA (whole-gait genomes)",
}


def engine_label(engine: str) -> str:
    """``"PyBullet"`` or ``"MuJoCo"``: the engine as its makers write it."""
    return ENGINE_NAMES.get(engine, engine)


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
    """The line every figure and the table carry: engine, scale, seeds, budget, window."""
    return (
        f"engine {meta['engine']}, scale {meta['scale']}, {seeds_text(meta['seeds'])}, "
        f"budget {meta['budget']:,} evaluations per run, window {meta['window']:g} s"
    )
