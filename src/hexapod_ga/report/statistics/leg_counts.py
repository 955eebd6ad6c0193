"""The strategies as legs are added: the summaries of one engine and fitness at two or more leg
counts (``robot.legs``), with all legs working.

===================================  ==========================================================
output                               what
===================================  ==========================================================
``{figures}/{engine}/{fitness}/      best fitness (the best among each leg count's common
final-best-by-legs.{pdf,png}``       evaluation count) against the number of legs: a line per
                                     strategy through the means over seeds, one dot per seed
a section of ``findings.md``         at each leg count, decentralized against each other
                                     strategy: A12 and a two-sided Mann-Whitney U test,
                                     Holm-corrected over the leg counts for each other
                                     strategy; and whether the lead grows with the number of
                                     legs (below)
===================================  ==========================================================

**The trend** (``statistics.plan.LEGS_TREND``). For each other strategy, the log ratio of the
mean best fitness, decentralized / other, at each leg count; its least-squares slope per leg pair
over every leg count; and a permutation test (``statistics.trend.independent_levels_trend``):
each leg count's runs are runs of their own, so the strategies' labels are exchanged within
each leg count, independently, :data:`trend.PERMUTATIONS` times from a generator seeded with
:data:`trend.SEED` (the same p on every machine). Holm over the other strategies; "grows" or
"shrinks" only where p_Holm < 0.05, "cannot tell" otherwise; "too few seeds" where no outcome
could pass. A ratio, not a difference in metres (a longer robot may walk further whatever evolves
it) nor the A12 (which stops at 1.00 once every run of one strategy beats every run of the other,
where a lead can still grow).

Nothing here is drawn or written for a sweep of one leg count.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hexapod_ga.report import labels
from hexapod_ga.report.statistics import plan, stats, trend

if TYPE_CHECKING:
    pass

DECENTRALIZED = "decentralized"
CONDITION = "none"  # all legs working: the only condition every leg count shares
COLUMN = "best_fitness_common"
Summary = tuple[pd.DataFrame, pd.DataFrame, dict]


@dataclass(frozen=True)
class LegCounts:
    """The summaries of one engine and fitness, fewest legs first.

    Attributes:
        engine, fitness: the setting the leg counts share.
        legs: the leg counts, ascending.
        finals: each leg count's ``finals.parquet`` rows with all legs working, in that order.
        metas: each leg count's ``meta.json``, in that order.
    """

    engine: str
    fitness: str
    legs: tuple[int, ...]
    finals: tuple[pd.DataFrame, ...]
    metas: tuple[dict, ...]

    @property
    def strategies(self) -> list[str]:
        """The strategies every leg count ran, in the report's order."""
        common = set.intersection(*(set(meta["strategies"]) for meta in self.metas))
        return labels.ordered(common, labels.STRATEGIES)

    def sample(self, strategy: str, index: int) -> np.ndarray:
        """One strategy's final best fitness at the ``index``-th leg count, one value a seed."""
        finals = self.finals[index]
        return finals.loc[finals["strategy"] == strategy, COLUMN].to_numpy(dtype=float)


def leg_counts(summaries: Sequence[Summary]) -> list[LegCounts]:
    """The engines and fitnesses that the summaries hold at two or more leg counts, each with
    the condition of all legs working, in the report's order of settings."""
    groups: dict[tuple[str, str], list[Summary]] = {}
    for summary in summaries:
        meta = summary[2]
        # a damaged setting is compared with its undamaged twin, not across leg counts
        if CONDITION in meta["conditions"] and labels.damage_of(meta) == "none":
            groups.setdefault((str(meta["engine"]), str(meta["fitness"])), []).append(summary)
    found = []
    for (engine, fitness), group in groups.items():
        if len(group) < 2:
            continue
        group = sorted(group, key=lambda s: int(labels.legs_of(s[2])))
        found.append(
            LegCounts(
                engine=engine,
                fitness=fitness,
                legs=tuple(int(labels.legs_of(meta)) for _, _, meta in group),
                finals=tuple(f[f["ablate"] == CONDITION] for _, f, _ in group),
                metas=tuple(meta for _, _, meta in group),
            )
        )
    return sorted(
        found, key=lambda g: labels.setting_rank((g.engine, g.fitness, labels.SIX_LEGS, "none"))
    )


# -- the tests ------------------------------------------------------------------------------
def _a12s(group: LegCounts, other: str) -> np.ndarray:
    """A12 of decentralized against ``other`` at each leg count."""
    return np.array(
        [
            stats.vargha_delaney_a12(group.sample(DECENTRALIZED, i), group.sample(other, i))
            for i in range(len(group.legs))
        ]
    )


def trend_of(group: LegCounts, other: str) -> trend.Trend:
    """The trend of decentralized's lead over ``other`` with the legs (the module's text)."""
    return trend.independent_levels_trend(
        np.asarray(group.legs, dtype=float) / 2,
        [group.sample(DECENTRALIZED, i) for i in range(len(group.legs))],
        [group.sample(other, i) for i in range(len(group.legs))],
    )


def comparisons(group: LegCounts) -> pd.DataFrame:
    """One row per other strategy and leg count: means, s.d., A12, p, p_Holm (over the leg
    counts), the verdict; and per other strategy the ratio of means at each leg count, the
    trend's slope and its permutation p."""
    rows = []
    for other in [s for s in group.strategies if s != DECENTRALIZED]:
        pairs = [
            (group.sample(DECENTRALIZED, i), group.sample(other, i)) for i in range(len(group.legs))
        ]
        tests = stats.location_tests(pairs)
        a12s = _a12s(group, other)
        found = trend_of(group, other)
        for i, legs in enumerate(group.legs):
            a, b = pairs[i]
            rows.append(
                {
                    "opponent": other,
                    "legs": legs,
                    "decentralized_mean": a.mean(),
                    "decentralized_sd": a.std(ddof=1) if a.size > 1 else np.nan,
                    "other_mean": b.mean(),
                    "other_sd": b.std(ddof=1) if b.size > 1 else np.nan,
                    "a12": a12s[i],
                    "p": tests.p[i],
                    "p_holm": tests.p_holm[i],
                    "untested": tests.untested[i],
                    "ratio": float(np.exp(found.log_ratios[i])),
                    "slope": found.slope,
                    "trend_p": found.p,
                }
            )
    return pd.DataFrame(rows)


def _verdict(row: pd.Series) -> str:
    if row["untested"]:
        return row["untested"]
    return plan.LEGS_FINAL.words.verdict(row["a12"] - 0.5, row["p_holm"], row["opponent"])


def trend_table(table: pd.DataFrame) -> pd.DataFrame:
    """One row per other strategy: the ratios at each leg count, the slope, ``p``, ``p_holm``
    (Holm over the other strategies) and ``verdict``."""
    rows = []
    for other, cells in table.groupby("opponent", sort=False):
        # judged only where every leg count's own comparison could be
        too_few = (cells["untested"] == stats.TOO_FEW_SEEDS).any()
        first = cells.iloc[0]
        rows.append(
            {
                "opponent": other,
                "ratios": cells["ratio"].to_numpy(),
                "slope": first["slope"],
                "p": np.nan if too_few else first["trend_p"],
                "untested": stats.TOO_FEW_SEEDS if too_few else "",
            }
        )
    trends = pd.DataFrame(rows)
    trends["p_holm"] = stats.holm(trends["p"].to_numpy(dtype=float))
    words = plan.LEGS_TREND.words
    trends["verdict"] = [
        row.untested
        or trend.trend_verdict(
            row.slope, row.p_holm, (words.positive, words.negative, words.undecided), plan.ALPHA
        )
        for row in trends.itertuples()
    ]
    return trends


def to_markdown(groups: Sequence[LegCounts]) -> str:
    """The findings' section on the leg counts; empty without two leg counts of one setting."""
    lines: list[str] = []
    for group in groups:
        table = comparisons(group)
        legs_text = ", ".join(map(str, group.legs))
        name = labels.setting_label({"engine": group.engine, "fitness": group.fitness})
        lines += [
            "",
            f"## {name}: {DECENTRALIZED} as legs are added ({legs_text} legs)",
            "",
            *(labels.provenance(meta) + "." for meta in group.metas),
            "",
        ]
        if table.empty:
            lines.append(f"Nothing to compare: {DECENTRALIZED} and another strategy are needed.")
            continue
        lines += [
            f"**Ahead at each leg count?** Best fitness with all legs working, after each leg "
            f"count's common evaluation count; A12 of {DECENTRALIZED} against each other "
            "strategy (p_Holm: Mann-Whitney U, Holm over the leg counts): verdict.",
            "",
            "| against | legs | " + f"{DECENTRALIZED} | other | A12 (p_Holm): verdict |",
            "|---|---|---|---|---|",
        ]
        for _, row in table.iterrows():
            p = labels.p_value_text(row["p_holm"])
            lines.append(
                f"| {row['opponent']} | {row['legs']} | {_mean_sd(row, 'decentralized')} | "
                f"{_mean_sd(row, 'other')} | {row['a12']:.2f} ({p}): {_verdict(row)} |"
            )
        lines += [
            "",
            "**Does the lead grow with the legs?** The ratio of the mean best fitness, "
            f"{DECENTRALIZED} / other, at each leg count; the slope of its log per leg pair, least "
            "squares over every leg count; p_Holm: a permutation test exchanging the strategies' "
            f"runs within each leg count ({trend.PERMUTATIONS:,} permutations), Holm over the "
            "other strategies (docs/statistics.md): verdict.",
            "",
            "| against | ratio of means at " + ", ".join(f"{n}" for n in group.legs) + " legs | "
            "slope of the log ratio per leg pair | p_Holm | verdict |",
            "|---|---|---|---|---|",
        ]
        for row in trend_table(table).itertuples():
            ratios = ", ".join(f"{r:.2f}" for r in row.ratios)
            p = labels.p_value_text(row.p_holm)
            lines.append(f"| {row.opponent} | {ratios} | {row.slope:+.3f} | {p} | {row.verdict} |")
    return "\n".join(lines) + ("\n" if lines else "")


def _mean_sd(row: pd.Series, which: str) -> str:
    sd = row[f"{which}_sd"]
    return f"{row[f'{which}_mean']:.2f}" + ("" if np.isnan(sd) else f" ± {sd:.2f}")
