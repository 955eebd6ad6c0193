"""The names a run and a sweep may take, each read from where it is defined.

==============  =============================================================================
name            from
==============  =============================================================================
engines         ``settings.Engine`` (PyBullet, the reference, first)
fitnesses       ``settings.FitnessName`` (the paper's first)
scales          the files of ``conf/scale/`` (Hydra's scale group)
conditions      ``"none"`` and every leg index of a Mantis as a string: ``conditions(legs)``
                for one leg count, ``CONDITIONS`` for any (0-7)
leg counts      ``robot.LEG_COUNTS``
==============  =============================================================================

The strategies' names are their registry's, ``hexapod_ga.evolve.strategies.STRATEGIES``. The
workflow (``workflow/rules/common.smk``), the report's labels and Hydra's checks read these.
"""

from __future__ import annotations

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine, FitnessName

CONF_DIR = robot.REPO_ROOT / "conf"
ENGINES: tuple[str, ...] = tuple(engine.value for engine in Engine)
FITNESSES: tuple[str, ...] = tuple(fitness.value for fitness in FitnessName)
LEG_COUNTS: tuple[int, ...] = robot.LEG_COUNTS


def conditions(legs: int) -> tuple[str, ...]:
    """The conditions of a run with ``legs`` legs: ``"none"`` and each leg index."""
    return ("none", *(str(leg) for leg in range(legs)))


CONDITIONS: tuple[str, ...] = conditions(max(LEG_COUNTS))


def group_options(group: str) -> list[str]:
    """The choices of a Hydra config group: its YAML files in ``conf/<group>/``, sorted."""
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


SCALES: tuple[str, ...] = tuple(group_options("scale"))
