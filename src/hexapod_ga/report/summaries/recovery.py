"""How a run recovers from a leg that fails in the middle of it (``docs/damage.md``).

A run whose leg fails at evaluation ``at`` has three numbers from its ``best.json``: the best
fitness found before the damage (``before``), that gait scored again with the leg failed
(``after``: what the robot had when the leg failed, where its best so far restarts) and the
evaluation. Its curve (best so far at every effective generation) gives the rest:

================================  ================================================================
measure                           what
================================  ================================================================
``best_after_{k}``                the best so far ``k`` evaluations after the damage (300, 600,
                                  900), read at the last curve point at or before ``at + k``
``generations_after_{k}``         the strategy's generations finished in those ``k`` evaluations
``kept_after_{k}``                ``best_after_{k}`` as a fraction of ``before``
``regained_after_{k}``            the share of the loss made good: ``(best - after) / (before -
                                  after)``; NaN where the damage cost nothing (``after >= before``)
``evaluations_to_{90}``           the evaluations after the damage until the best so far first
                                  reaches 90 % of ``before`` (0 if ``after`` already does)
``censored_{90}``                 whether it never did within the budget; ``evaluations_to_90`` is
                                  then the evaluations the run had left, a lower bound
================================  ================================================================

Every run has the same budget and the same damage point in a damage study, so a censored run's
evaluations-to-90 % is known to exceed every observed one; ranking it above them all is exact
for a rank test (Gehan's generalised Wilcoxon test with one common censoring time is the Mann-
Whitney test with the censored runs tied at the top). :func:`ranked_evaluations_to` gives that.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from hexapod_ga.report.summaries import run_order

AFTER = (300, 600, 900)  # evaluations after the damage at which the best so far is read
LEVEL = 0.9  # the fraction of the pre-damage fitness whose regaining is timed


@dataclass(frozen=True)
class Damage:
    """What a damaged run's ``best.json`` says of its damage.

    Attributes:
        at: the evaluation at which the leg failed.
        before: the best fitness before it.
        after: that gait's fitness with the leg failed (the best so far from then on).
        budget: the run's evaluations in all.
        generation: evaluations per generation of the run's strategy.
    """

    at: int
    before: float
    after: float
    budget: int
    generation: int


def best_at(curve: pd.DataFrame, evaluations: int) -> float:
    """The best so far at the last curve point at or before ``evaluations`` (NaN before the
    first). ``curve`` has columns ``evaluations`` and ``best_so_far``, sorted."""
    done = curve[curve["evaluations"] <= evaluations]
    return float(done["best_so_far"].iloc[-1]) if len(done) else float("nan")


def evaluations_to(curve: pd.DataFrame, damage: Damage, level: float = LEVEL) -> tuple[int, bool]:
    """The evaluations after the damage until the best so far first reaches ``level`` of the
    fitness before it, and whether that never happened (censored: then the evaluations left)."""
    target = level * damage.before
    if damage.after >= target:
        return 0, False
    later = curve[(curve["evaluations"] > damage.at) & (curve["best_so_far"] >= target)]
    if len(later):
        return int(later["evaluations"].iloc[0]) - damage.at, False
    return damage.budget - damage.at, True


def recovery(curve: pd.DataFrame, damage: Damage, after: Sequence[int] = AFTER) -> dict:
    """The recovery measures of one run (the module's table), as one row."""
    curve = curve.sort_values("evaluations")
    row: dict[str, float | int | bool] = {
        "damage_at": damage.at,
        "before": damage.before,
        "after": damage.after,
        "kept_at_damage": damage.after / damage.before if damage.before else float("nan"),
    }
    lost = damage.before - damage.after
    for k in after:
        reached = damage.at + k <= damage.budget
        best = best_at(curve, damage.at + k) if reached else float("nan")
        row[f"best_after_{k}"] = best
        row[f"generations_after_{k}"] = k // damage.generation if reached else -1
        row[f"kept_after_{k}"] = best / damage.before if damage.before else float("nan")
        row[f"regained_after_{k}"] = (best - damage.after) / lost if lost > 0 else float("nan")
    evaluations, censored = evaluations_to(curve, damage)
    percent = round(100 * LEVEL)
    row[f"evaluations_to_{percent}"] = evaluations
    row[f"censored_{percent}"] = censored
    return row


def ranked_evaluations_to(values: np.ndarray, censored: np.ndarray) -> np.ndarray:
    """Evaluations-to-level ready for a rank test: each censored run one evaluation past the
    largest value of any run, so that all censored runs tie above every observed one."""
    values = np.asarray(values, dtype=float)
    censored = np.asarray(censored, dtype=bool)
    return np.where(censored, values.max(initial=0.0) + 1.0, values)


RUN = ["strategy", "ablate", "seed"]  # a run of a setting


def recovery_runs(curves: pd.DataFrame, finals: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """The recovery measures of every damaged run of a setting's summary: one row per run
    (``strategy``, ``ablate``, ``seed``, then every column of :func:`recovery`), in the
    canonical run order (:mod:`run_order`).

    Args:
        curves: the setting's ``curves.parquet`` (``evaluations``, ``best_so_far`` per run).
        finals: its ``finals.parquet``, with a damaged setting's ``damage_at``,
            ``before_damage``, ``at_damage`` and ``generation_size`` per run.
        meta: its ``meta.json`` (``budget``: every run's evaluations in all).
    """
    by_run = {key: curve for key, curve in curves.groupby(RUN, sort=False)}
    rows = []
    for run in finals.itertuples(index=False):
        key = (str(run.strategy), str(run.ablate), int(run.seed))
        damage = Damage(
            at=int(run.damage_at),
            before=float(run.before_damage),
            after=float(run.at_damage),
            budget=int(meta["budget"]),
            generation=int(run.generation_size),
        )
        curve = by_run.get(key, curves.iloc[:0])
        rows.append(dict(zip(RUN, key, strict=True)) | recovery(curve, damage))
    rows.sort(key=lambda row: run_order.run_rank(row["strategy"], row["ablate"], row["seed"]))
    return pd.DataFrame(rows, columns=[*RUN, *MEASURES])


# the columns of :func:`recovery`, in its order
MEASURES = tuple(
    recovery(pd.DataFrame({"evaluations": [], "best_so_far": []}), Damage(0, 1, 1, 0, 1))
)
