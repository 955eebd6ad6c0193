"""What only a composed run can say of a sweep: that each damage falls on a generation boundary
of every run it is swept with.

The sweep's own checks (``hexapod_ga.config.sweep.checks``) know its names and legs but not a
scale's budget or a strategy's generation size, which come from Hydra's config. Here one run of
each kind the damage meets (strategy, leg count, with or without a disabled leg: what a
generation's size depends on) is composed as ``python -m hexapod_ga`` would compose it, and the
run's own damage check (``run_checks.check_damage``) decides; its refusal becomes the sweep's
one line, naming the run it stops. Only a sweep with a damage composes anything.
"""

from __future__ import annotations

from hexapod_ga.config import damage as damages
from hexapod_ga.config.sweep.checks import Sweep, SweepError
from hexapod_ga.config.usage import UsageError
from hexapod_ga.evolve.compose import compose_config, to_run_config


def check_damages(sweep: Sweep) -> None:
    """Every damage of the sweep on a generation boundary of each strategy, leg count and
    condition it is swept with, inside the scale's budget.

    Raises:
        SweepError: ``damage=[none,1@610] is not allowed with strategy coev, ablate none: a
            generation boundary of coev inside the budget: a multiple of 300 from 300 to 1200``.
    """
    for text in sweep.damages:
        damage = damages.parse(text)
        if damage is None:
            continue
        for legs in sweep.legs:
            if damage.leg >= legs:
                continue
            conditions = sweep.conditions_of(legs, damage.folder)
            # a generation's size depends on whether a leg is disabled, not on which
            kinds = dict.fromkeys("none" if c == "none" else "leg" for c in conditions)
            for strategy in sweep.strategies:
                for kind in kinds:
                    ablate = next(c for c in conditions if (c == "none") == (kind == "none"))
                    _check_run(sweep, damage, strategy, legs, ablate)


def _check_run(sweep: Sweep, damage: damages.Damage, strategy: str, legs: int, ablate: str) -> None:
    """One run of the sweep composed with its damage; its refusal as the sweep's."""
    overrides = [
        f"strategy={strategy}",
        f"scale={sweep.scale}",
        f"robot.legs={legs}",
        f"ablate={ablate}",
        *damage.overrides(),
    ]
    try:
        to_run_config(compose_config(overrides))
    except UsageError as error:
        where = f"strategy {strategy}, ablate {ablate}" + (f", legs {legs}" if legs != 6 else "")
        raise SweepError("damage", list(sweep.damages), error.allowed, besides=where) from None
