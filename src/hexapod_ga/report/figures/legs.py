"""The strategies' final best against the number of legs (``final-best-by-legs``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hexapod_ga.report import labels, output
from hexapod_ga.report.statistics.leg_counts import LegCounts

if TYPE_CHECKING:
    import matplotlib.pyplot as plt


FIGURE_STEM = "final-best-by-legs"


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
