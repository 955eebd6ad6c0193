"""Decentralized against each other strategy over the evaluations: A12 and the ratio of mean best
fitness at each checkpoint (``decentralized-vs-others``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pandas as pd

from hexapod_ga.report import labels, output
from hexapod_ga.report.statistics import stats
from hexapod_ga.report.statistics.plan import DECENTRALIZED, opponents

if TYPE_CHECKING:
    import matplotlib.pyplot as plt


FIGURE_STEM = "decentralized-vs-others"


def comparison_figure(curves: pd.DataFrame, meta: dict) -> plt.Figure:
    """Over the whole budget, per condition (columns): A12 of decentralized against each other
    strategy on the best fitness so far (top, a line per opponent, 0.5 dashed), and each
    strategy's s.d. over seeds (bottom). The caller adds the provenance footer (``figures``)."""
    conditions = meta["conditions"]
    fig, axes = output.pyplot().subplots(
        2,
        len(conditions),
        # 3.2 in per condition, and at least 7 in, so that the legend and the caller's
        # provenance footer fit beside one condition
        figsize=(max(3.2 * len(conditions) + 0.6, 7.0), 4.8),
        sharex=True,
        squeeze=False,
        layout="constrained",
    )
    for column, ablate in enumerate(conditions):
        one = curves[curves["ablate"] == ablate]
        wide = one.pivot_table(
            index="evaluations", columns=["strategy", "seed"], values="best_so_far"
        )
        generations = wide.index.to_numpy() / meta["effective_generation"]
        top, bottom = axes[0, column], axes[1, column]
        present = set(wide.columns.get_level_values(0))
        for opponent in opponents(meta):
            if DECENTRALIZED in present and opponent in present:
                a12 = [
                    stats.vargha_delaney_a12(wide.loc[e, DECENTRALIZED], wide.loc[e, opponent])
                    for e in wide.index
                ]
                colour = labels.STRATEGY_COLOURS.get(opponent, "grey")
                top.plot(generations, a12, color=colour, linewidth=1.2)
        top.axhline(0.5, color="grey", linestyle="--", linewidth=0.8)
        top.set_ylim(-0.02, 1.02)
        top.set_title(labels.condition_of(meta, ablate))
        for strategy in meta["strategies"]:
            if strategy in present:
                sd = wide[strategy].std(axis=1, ddof=1)
                bottom.plot(
                    generations,
                    sd,
                    color=labels.STRATEGY_COLOURS.get(strategy, "grey"),
                    label=strategy,
                )
        bottom.set_xlabel(labels.GENERATIONS_AXIS)
        if column == 0:
            top.set_ylabel(f"A12, {DECENTRALIZED}\nagainst (colour)")
            bottom.set_ylabel("s.d. over seeds of\nbest fitness so far (m)")
    handles, names = axes[1, 0].get_legend_handles_labels()
    fig.legend(handles, names, loc="outside upper center", ncols=len(names))
    return fig
