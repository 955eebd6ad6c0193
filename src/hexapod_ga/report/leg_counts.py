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

**The trend.** For each other strategy, the least-squares slope of the A12s against the number of
legs, per leg pair (two legs), with a 95 % percentile interval from a bootstrap over seeds: each
strategy's runs at each leg count resampled with replacement, :data:`BOOTSTRAP_SAMPLES` times, from
a generator seeded with :data:`BOOTSTRAP_SEED` (so the interval is the same on every machine).
"grows" where the interval lies above 0, "shrinks" where below, "cannot tell" otherwise; "too few
seeds" where a leg count's own comparison is too few seeds to be tested (``stats.location_tests``):
a bootstrap of a seed or two has no spread to speak of. A12 needs no assumption on the fitness's
distribution, and its slope weighs each leg count alike whatever its fitness's scale; with three leg
counts and a few seeds per cell, only a large change of the lead can show.

Nothing here is drawn or written for a sweep of one leg count.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hexapod_ga.report import labels, output, stats

if TYPE_CHECKING:
    import matplotlib.pyplot as plt

DECENTRALIZED = "decentralized"
CONDITION = "none"  # all legs working: the only condition every leg count shares
COLUMN = "best_fitness_common"
FIGURE_STEM = "final-best-by-legs"
BOOTSTRAP_SAMPLES = 2000
BOOTSTRAP_SEED = 0
INTERVAL = 0.95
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
        if CONDITION in meta["conditions"]:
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
    return sorted(found, key=lambda g: labels.setting_rank((g.engine, g.fitness, "6")))


# -- the tests ------------------------------------------------------------------------------
def _a12s(group: LegCounts, other: str) -> np.ndarray:
    """A12 of decentralized against ``other`` at each leg count."""
    return np.array(
        [
            stats.vargha_delaney_a12(group.sample(DECENTRALIZED, i), group.sample(other, i))
            for i in range(len(group.legs))
        ]
    )


def _slopes(legs: Sequence[int], values: np.ndarray) -> np.ndarray:
    """Least-squares slopes of ``values`` (``(..., leg counts)``) against the number of leg
    pairs, rounded to 1e-12 so that a constant's slope is 0, not a rounding error's sign."""
    pairs = np.asarray(legs, dtype=float) / 2
    centred = pairs - pairs.mean()
    slopes = (np.asarray(values) * centred).sum(axis=-1) / (centred**2).sum()
    return np.round(slopes, 12) + 0.0


def _bootstrap_a12(a: np.ndarray, b: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """``(BOOTSTRAP_SAMPLES,)`` A12s of ``a`` against ``b``, each sample resampled."""
    a_star = a[rng.integers(0, a.size, (BOOTSTRAP_SAMPLES, a.size))]
    b_star = b[rng.integers(0, b.size, (BOOTSTRAP_SAMPLES, b.size))]
    wins = a_star[:, :, None] > b_star[:, None, :]
    ties = a_star[:, :, None] == b_star[:, None, :]
    return (wins.mean(axis=(1, 2))) + 0.5 * ties.mean(axis=(1, 2))


def trend(group: LegCounts, other: str) -> tuple[float, float, float]:
    """The slope of the A12s against the leg pairs and its bootstrap interval (module's text)."""
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    cells = [
        (group.sample(DECENTRALIZED, i), group.sample(other, i)) for i in range(len(group.legs))
    ]
    a12s = np.stack([_bootstrap_a12(a, o, rng) for a, o in cells], axis=1)
    tail = (1 - INTERVAL) / 2 * 100
    low, high = np.percentile(_slopes(group.legs, a12s), [tail, 100 - tail])
    return float(_slopes(group.legs, _a12s(group, other))), float(low), float(high)


def comparisons(group: LegCounts) -> pd.DataFrame:
    """One row per other strategy and leg count: means, s.d., A12, p, p_Holm (over the leg
    counts), the verdict; and per other strategy the trend's slope and interval."""
    rows = []
    for other in [s for s in group.strategies if s != DECENTRALIZED]:
        pairs = [
            (group.sample(DECENTRALIZED, i), group.sample(other, i)) for i in range(len(group.legs))
        ]
        tests = stats.location_tests(pairs)
        a12s = _a12s(group, other)
        slope, low, high = trend(group, other)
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
                    "slope": slope,
                    "slope_low": low,
                    "slope_high": high,
                }
            )
    return pd.DataFrame(rows)


def _verdict(row: pd.Series) -> str:
    if row["untested"]:
        return row["untested"]
    if row["p_holm"] < stats.ALPHA:
        return f"{DECENTRALIZED} ahead" if row["a12"] > 0.5 else f"{row['opponent']} ahead"
    return "cannot tell"


def _trend_verdict(low: float, high: float) -> str:
    if low > 0:
        return "grows"
    if high < 0:
        return "shrinks"
    return "cannot tell"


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
            "**Does the lead grow with the legs?** The slope of the A12s against the number of "
            f"leg pairs, with its {INTERVAL:.0%} bootstrap interval over seeds "
            f"({BOOTSTRAP_SAMPLES:,} resamples): verdict.",
            "",
            "| against | A12 at " + ", ".join(f"{n}" for n in group.legs) + " legs | slope "
            "per leg pair [interval] | verdict |",
            "|---|---|---|---|",
        ]
        for other, rows in table.groupby("opponent", sort=False):
            first = rows.iloc[0]
            a12s = ", ".join(f"{a:.2f}" for a in rows["a12"])
            # judged only where every leg count's own comparison could be: a bootstrap of a
            # seed or two has no spread to speak of
            if (rows["untested"] == stats.TOO_FEW_SEEDS).any():
                interval, verdict = "[--]", stats.TOO_FEW_SEEDS
            else:
                interval = f"[{first['slope_low']:+.3f}, {first['slope_high']:+.3f}]"
                verdict = _trend_verdict(first["slope_low"], first["slope_high"])
            lines.append(f"| {other} | {a12s} | {first['slope']:+.3f} {interval} | {verdict} |")
    return "\n".join(lines) + ("\n" if lines else "")


def _mean_sd(row: pd.Series, which: str) -> str:
    sd = row[f"{which}_sd"]
    return f"{row[f'{which}_mean']:.2f}" + ("" if np.isnan(sd) else f" ± {sd:.2f}")


# -- the figure ------------------------------------------------------------------------------
def figure(group: LegCounts) -> plt.Figure:
    """Best fitness against the number of legs: a line per strategy through the means, one dot
    per seed (nudged apart by strategy)."""
    fig, ax = output.pyplot().subplots(figsize=(6.4, 4.4), layout="constrained")
    strategies = group.strategies
    rng = np.random.default_rng(0)  # the dots' jitter: the same figure every time
    width = 0.5  # of a leg pair's spacing of 2, shared by the strategies' dots
    for k, strategy in enumerate(strategies):
        colour = labels.STRATEGY_COLOURS.get(strategy, "grey")
        shift = (k - (len(strategies) - 1) / 2) * width / max(len(strategies), 1)
        means = []
        for i, legs in enumerate(group.legs):
            values = group.sample(strategy, i)
            x = legs + shift + rng.uniform(-0.04, 0.04, values.size)
            ax.scatter(x, values, s=16, color=colour, alpha=0.8, zorder=3)
            means.append(values.mean() if values.size else np.nan)
        ax.plot(
            np.asarray(group.legs) + shift, means, color=colour, marker="_", ms=14, label=strategy
        )
    ax.set_xticks(group.legs, [labels.legs_label(str(n)) for n in group.legs])
    ax.set_xlabel("the Mantis's number of legs")
    ax.set_ylabel("best fitness (m)")
    name = labels.setting_label({"engine": group.engine, "fitness": group.fitness})
    ax.set_title(f"{name}: best fitness against the number of legs, all legs working")
    fig.legend(
        loc="outside upper center",
        ncols=len(strategies),
        title="strategy: mean over seeds (line), one dot per seed",
    )
    return fig
