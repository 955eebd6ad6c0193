"""The evaluation counts a sweep's runs are compared at, and whether the lead grows over them.

:func:`checkpoint_evaluations` and :func:`best_so_far_at` give the counts and each run's best
fitness after each (the findings' "ahead?" rows). :func:`budget_trend` puts the question "does
decentralized's lead grow with the budget?" to every count, for the studies whose plan asks it
(``statistics.plan.BUDGET_TREND``): at each count the log ratio of the strategies' mean best
fitness, its least-squares slope per doubling of the evaluations over every count, and a
permutation test that moves whole runs' histories between the strategies (the counts are one
run read at different times: ``statistics.trend.shared_runs_trend``), Holm-corrected over the
opponents in each condition. :func:`to_markdown` is the findings' section on it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from hexapod_ga.report import labels
from hexapod_ga.report.statistics import plan, stats, trend

CHECKPOINTS = (*plan.EARLY_FRACTIONS, 1.0)  # of the common count, and of each anchor count
Summary = tuple[pd.DataFrame, pd.DataFrame, dict]


def checkpoint_evaluations(meta: dict, anchors: Sequence[int] = ()) -> list[int]:
    """The evaluation counts compared: each fraction of :data:`CHECKPOINTS` of the common count
    and of each anchor count below it (e.g. the first study's 1,500, for a longer study), rounded
    down to a whole effective generation (the curves have one row per effective generation)."""
    common, step = meta["common_evaluations"], meta["effective_generation"]
    counts = [
        max(step, int(fraction * anchor) // step * step)
        for anchor in (*(a for a in anchors if a < common), common)
        for fraction in CHECKPOINTS
    ]
    return sorted(set(counts))


def best_so_far_at(curves: pd.DataFrame, evaluations: int) -> pd.DataFrame:
    """Each run's best fitness after ``evaluations`` (its curve's row at that count):
    ``strategy``, ``ablate``, ``seed``, ``best_so_far``."""
    at = curves[curves["evaluations"] == evaluations]
    runs = curves.drop_duplicates(["strategy", "ablate", "seed"])
    if len(at) != len(runs):
        raise ValueError(
            f"{len(runs) - len(at)} runs have no curve point at {evaluations} evaluations"
        )
    return at[["strategy", "ablate", "seed", "best_so_far"]].reset_index(drop=True)


def histories(curves: pd.DataFrame, strategy: str, ablate: str, counts: Sequence[int]):
    """One strategy's runs' best fitness at each count: shape ``(seeds, counts)``, seeds in
    order."""
    chosen = curves[
        (curves["strategy"] == strategy)
        & (curves["ablate"] == ablate)
        & curves["evaluations"].isin(counts)
    ]
    wide = chosen.pivot_table(index="seed", columns="evaluations", values="best_so_far")
    return wide[list(counts)].to_numpy(dtype=float)


def budget_trend(curves: pd.DataFrame, meta: dict, counts: Sequence[int]) -> pd.DataFrame:
    """One row per condition and opponent: the ratio of means at each count (``ratios``), the
    ``slope`` of their logs per doubling, ``p`` (permutations of whole runs), ``p_holm`` (Holm
    over the opponents of the condition), ``permutations`` and ``verdict``."""
    decentralized = plan.DECENTRALIZED
    x = np.log2(np.asarray(counts, dtype=float))
    rows = []
    for ablate in meta["conditions"]:
        block = []
        a = histories(curves, decentralized, ablate, counts)
        for opponent in (s for s in meta["strategies"] if s != decentralized):
            b = histories(curves, opponent, ablate, counts)
            found = trend.shared_runs_trend(x, a, b)
            too_few = trend.smallest_p(len(a), len(b)) * (len(meta["strategies"]) - 1)
            block.append(
                {
                    "ablate": ablate,
                    "opponent": opponent,
                    "ratios": np.exp(found.log_ratios),
                    "slope": found.slope,
                    "p": found.p if too_few < plan.ALPHA else np.nan,
                    "untested": "" if too_few < plan.ALPHA else stats.TOO_FEW_SEEDS,
                    "permutations": found.permutations,
                }
            )
        p_holm = stats.holm(np.array([row["p"] for row in block]))
        for row, p in zip(block, p_holm, strict=True):
            words = plan.BUDGET_TREND.words
            row["p_holm"] = p
            row["verdict"] = row["untested"] or trend.trend_verdict(
                row["slope"], p, (words.positive, words.negative, words.undecided), plan.ALPHA
            )
        rows += block
    return pd.DataFrame(rows)


def to_markdown(
    summaries: Sequence[Summary], anchors: Sequence[int], study: plan.Study | None
) -> str:
    """The findings' section on the lead over the budget, for a study whose plan asks it
    (:data:`plan.BUDGET_TREND`); empty otherwise."""
    if study is None or plan.BUDGET_TREND.key not in study.claims:
        return ""
    lines: list[str] = []
    for curves, _, meta in summaries:
        counts = checkpoint_evaluations(meta, anchors)
        table = budget_trend(curves, meta, counts)
        lines += [
            "",
            f"## {labels.setting_label(meta)}: does the lead grow with the budget?",
            "",
            "At each of the counts "
            + ", ".join(f"{c:,}" for c in counts)
            + f" evaluations, the ratio of the mean best fitness, {plan.DECENTRALIZED} / other; "
            "the slope of its log per doubling of the evaluations, least squares over every "
            "count; p: the share of the splits of the runs between the two strategies (whole "
            "histories moved, all of them enumerated where they are few) whose slope is as far "
            "from 0; p_Holm over the other strategies (docs/statistics.md): verdict.",
            "",
            "| condition | against | ratio of means at each count | slope of the log ratio "
            "per doubling | p_Holm | verdict |",
            "|---|---|---|---|---|---|",
        ]
        for _, row in table.iterrows():
            ratios = ", ".join(f"{r:.2f}" for r in row["ratios"])
            lines.append(
                f"| {labels.condition_of(meta, row['ablate'])} | "
                f"{row['opponent']} | {ratios} | {row['slope']:+.3f} | "
                f"{labels.p_value_text(row['p_holm'])} | {row['verdict']} |"
            )
    return "\n".join(lines) + ("\n" if lines else "")
