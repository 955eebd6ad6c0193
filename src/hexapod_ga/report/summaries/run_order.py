"""The canonical order of a sweep's runs, in which every summary lists them: strategies and
conditions as :mod:`hexapod_ga.report.labels` lists them (unknown names last), then seeds; so
that the same runs give the same bytes however they were read (from run folders in any order,
or from the pieces of a sweep)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from hexapod_ga.report import labels

if TYPE_CHECKING:  # only named in annotations: the catalog and the workflow import no pandas here
    import pandas as pd

KEYS = ["engine", "fitness", "strategy", "ablate", "seed"]


def sort_frame_key(column: pd.Series) -> pd.Series:
    """``sort_values``' key: setting axes, strategies and conditions by their rank."""
    if column.name in labels.AXIS_ORDER:
        return column.map(rank_of(labels.AXIS_ORDER[str(column.name)]))
    if column.name == "strategy":
        return column.map(rank_of(labels.STRATEGIES))
    if column.name == "ablate":
        return column.map(rank_of(labels.CONDITIONS))
    return column


def rank_of(order: tuple[str, ...]) -> dict[str, int]:
    """Each name's place in ``order``."""
    return {name: i for i, name in enumerate(order)}


def canonical_order(frame: pd.DataFrame, extra: list[str]) -> pd.DataFrame:
    """The frame's rows by run (:data:`KEYS`), then by ``extra`` columns, stably."""
    return frame.sort_values([*KEYS, *extra], key=sort_frame_key, kind="stable").reset_index(
        drop=True
    )


def sorted_runs(runs: Sequence[Any]) -> list[Any]:
    """Run folders (anything with a ``key``: engine, fitness, strategy, ablate, seed) in the
    canonical order."""
    return sorted(runs, key=lambda run: run_rank(*run.key[2:]))


def run_rank(strategy: str, ablate: str, seed: int) -> tuple[int, int, int]:
    """A run's place in the canonical order: strategies, then conditions as :mod:`labels` lists
    them (unknown names last), then seeds."""
    strategies, conditions = rank_of(labels.STRATEGIES), rank_of(labels.CONDITIONS)
    return (
        strategies.get(strategy, len(strategies)),
        conditions.get(str(ablate), len(conditions)),
        int(seed),
    )


def sorted_records(runs: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Run records (``meta.json``'s ``runs``) in the canonical order."""
    return sorted(runs, key=lambda r: run_rank(r["strategy"], r["ablate"], r["seed"]))
