"""The analysis plan's claim "recovery" put to a damaged setting's runs (``docs/statistics.md``).

For each damaged setting and condition, decentralized against each other strategy present on
the plan's two measures (:data:`MEASURES`, from :func:`recovery.recovery_runs`): the
evaluations after the damage until the best so far regains 90 % of the fitness before it (fewer
is better; a run that never does ranked above every run that does,
:func:`recovery.ranked_evaluations_to`) and the fraction of that fitness the best so far holds
900 evaluations after the damage (more is better). Each comparison: the two-sided exact
Mann-Whitney U test and A12, the probability that a decentralized run recovers better than the
opponent's (fewer evaluations, or more kept); Holm over the family, the two measures times the
opponents (:data:`plan.RECOVERY`); the plan's words, a direction only where ``p_Holm < 0.05``.

:func:`recovery_tests` computes the numbers; :func:`to_markdown` writes the findings' section,
:func:`findings_section` both for a sweep's summaries.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import pandas as pd

from hexapod_ga.report import labels
from hexapod_ga.report.statistics import plan, stats
from hexapod_ga.report.statistics.plan import DECENTRALIZED, opponents
from hexapod_ga.report.summaries import damaged_settings, recovery


class Measure(NamedTuple):
    column: str  # of recovery.recovery_runs
    text: str  # in the findings
    lower_is_better: bool


_PERCENT = round(100 * recovery.LEVEL)
_LATE = recovery.AFTER[-1]
MEASURES = (
    Measure(f"evaluations_to_{_PERCENT}", f"evaluations to {_PERCENT} %", True),
    Measure(f"kept_after_{_LATE}", f"fraction kept {_LATE:,} evaluations after", False),
)
CENSORED = f"censored_{_PERCENT}"


def recovery_tests(runs: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """The recovery comparisons of one damaged setting: one row per condition, measure and
    opponent (in that order).

    Columns: ``ablate``, ``measure`` (a :data:`MEASURES` column), ``opponent``, ``n_a`` and
    ``n_b`` (decentralized's and the opponent's runs), ``a12`` (the probability that a
    decentralized run recovers better), ``p``, ``p_holm`` (Holm over the condition's measures
    times opponents; NaN where not tested), ``untested`` (why not, or "") and ``verdict``.
    """
    rows = []
    for ablate in meta["conditions"]:
        block, pairs = [], []
        for measure in MEASURES:
            for opponent in opponents(meta):
                a, b = _pair(runs, measure, ablate, opponent)
                # better as larger: A12 and the direction read decentralized's way
                better_a, better_b = (-a, -b) if measure.lower_is_better else (a, b)
                block.append(
                    {
                        "ablate": ablate,
                        "measure": measure.column,
                        "opponent": opponent,
                        "n_a": a.size,
                        "n_b": b.size,
                        "a12": stats.vargha_delaney_a12(better_a, better_b),
                    }
                )
                pairs.append((a, b))
        tests = stats.location_tests(pairs)
        for i, row in enumerate(block):
            row |= {name: column[i] for name, column in tests.columns().items()}
            row["verdict"] = tests.untested[i] or plan.RECOVERY.words.verdict(
                row["a12"] - 0.5, tests.p_holm[i], row["opponent"], plan.ALPHA
            )
        rows += block
    columns = ["ablate", "measure", "opponent", "n_a", "n_b", "a12", "p", "p_holm", "untested"]
    return pd.DataFrame(rows, columns=[*columns, "verdict"])


def _pair(
    runs: pd.DataFrame, measure: Measure, ablate: str, opponent: str
) -> tuple[np.ndarray, np.ndarray]:
    """Decentralized's and the opponent's values of ``measure`` in condition ``ablate``; for
    evaluations-to-90 % ranked together, so that every censored run of either ties above every
    observed one of both."""
    chosen = runs[(runs["ablate"] == ablate) & runs["strategy"].isin([DECENTRALIZED, opponent])]
    values = chosen[measure.column].to_numpy(dtype=float)
    if measure.column == MEASURES[0].column:
        values = recovery.ranked_evaluations_to(values, chosen[CENSORED].to_numpy(dtype=bool))
    strategy = chosen["strategy"].to_numpy()
    return values[strategy == DECENTRALIZED], values[strategy == opponent]


# -- the findings' section -------------------------------------------------------------------
def findings_section(summaries: Sequence[tuple[pd.DataFrame, pd.DataFrame, dict]]) -> str:
    """The findings' recovery section of the damaged settings among ``summaries`` (each
    ``(curves, finals, meta)``, every setting of a sweep), in their order; empty where none is
    damaged.

    Raises:
        UsageError: a damaged setting without its twin (:func:`damaged_settings.damaged_settings`).
    """
    if all(damaged_settings.damage_of(meta) == damaged_settings.NONE for *_, meta in summaries):
        return ""
    parts = []
    for setting in damaged_settings.damaged_settings(summaries):
        curves, finals, meta = setting.damaged
        runs = recovery.recovery_runs(curves, finals, meta)
        parts.append((runs, recovery_tests(runs, meta), meta))
    return to_markdown(parts)


def to_markdown(parts: Sequence[tuple[pd.DataFrame, pd.DataFrame, dict]]) -> str:
    """The findings' recovery section: for each damaged setting (its :func:`recovery_runs`, its
    :func:`recovery_tests` and its ``meta.json``) a heading, the provenance and a table, a row
    per condition and measure; empty for no damaged setting."""
    if not parts:
        return ""
    lines = [
        "",
        "# Recovery: a leg fails mid-run",
        "",
        f'The analysis plan\'s claim "{plan.RECOVERY.key}" ({plan.RECOVERY.paper}). After the '
        f"damage: the evaluations until the best so far regains {_PERCENT} % of the fitness "
        "before it, median over seeds with how many runs never did (censored at the "
        "evaluations they had left, ranked above every run that did), and the fraction of "
        f"that fitness the best so far holds {_LATE:,} evaluations after the damage, mean ± "
        f"s.d. over seeds. Against each other strategy: A12, the probability that a "
        f"{DECENTRALIZED} run recovers better (fewer evaluations, or more kept), and p_Holm, "
        "two-sided exact Mann-Whitney U test Holm-corrected over the two measures times the "
        f"opponents; a verdict names a direction only where p_Holm < {plan.ALPHA:g}.",
    ]
    for runs, tests, meta in parts:
        lines += ["", f"## {damaged_settings.heading(meta)}", "", labels.provenance(meta) + ".", ""]
        if not opponents(meta):
            lines.append(f"Nothing to compare: {DECENTRALIZED} and another strategy are needed.")
            continue
        lines += _table(runs, tests, meta)
    return "\n".join(lines) + "\n"


def _table(runs: pd.DataFrame, tests: pd.DataFrame, meta: dict) -> list[str]:
    strategies, others = meta["strategies"], opponents(meta)
    header = ["condition", "measure", *strategies, *(f"against {o}" for o in others)]
    lines = [_row(header), _row(["---"] * len(header))]
    for ablate in meta["conditions"]:
        for measure in MEASURES:
            cells = [labels.condition_of(meta, ablate), measure.text]
            for strategy in strategies:
                one = runs[(runs["strategy"] == strategy) & (runs["ablate"] == ablate)]
                cells.append(_summary_text(one, measure))
            for opponent in others:
                row = tests[
                    (tests["ablate"] == ablate)
                    & (tests["measure"] == measure.column)
                    & (tests["opponent"] == opponent)
                ].iloc[0]
                cells.append(_comparison_text(row))
            lines.append(_row(cells))
    return lines


def _summary_text(one: pd.DataFrame, measure: Measure) -> str:
    """``300 (2 of 10 never)`` for evaluations to 90 %, ``0.93 ± 0.05`` for the fraction kept."""
    if one.empty:
        return "--"
    values = one[measure.column].to_numpy(dtype=float)
    if measure.column == MEASURES[0].column:
        never = int(one[CENSORED].sum())
        return f"{np.median(values):,.0f} ({never} of {len(one)} never)"
    if len(values) < 2:
        return f"{values.mean():.2f}"
    return f"{values.mean():.2f} ± {values.std(ddof=1):.2f}"


def _comparison_text(row: pd.Series) -> str:
    a12 = f"{row['a12']:.2f}" if np.isfinite(row["a12"]) else "--"
    if row["untested"]:
        return f"{a12}: {row['verdict']}"
    return f"{a12} ({labels.p_value_text(row['p_holm'])}): {row['verdict']}"


def _row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cells) + " |"
