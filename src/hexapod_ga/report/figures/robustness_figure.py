"""The robustness figure: ``{figures}/{engine}/{fitness}/robustness.{pdf,png}``, the fraction of
its fitness each run's best gait keeps per test family (the numbers from
:mod:`hexapod_ga.report.summaries.robustness_runs`; the command line is
:mod:`hexapod_ga.report.tables.robustness_summary`'s)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402

from hexapod_ga.replay import robustness_tests  # noqa: E402
from hexapod_ga.report import labels, output  # noqa: E402
from hexapod_ga.report.figures.provenance import fitted, provenance_footer  # noqa: E402
from hexapod_ga.report.summaries.robustness_runs import (  # noqa: E402
    FAMILY_LABELS,
    FIGURE_STEM,
    Summary,
    run_fractions,
)


def robustness_figure(rows: pd.DataFrame, meta: dict) -> plt.Figure:
    """Fraction kept per test family, strategies side by side, one dot per seed, one panel per
    condition; a bar at the median over seeds, a dashed line at 1 (all kept)."""
    fractions = run_fractions(rows)
    fractions = fractions.assign(family_label=fractions["family"].map(FAMILY_LABELS))
    conditions = meta["conditions"]
    strategies = meta["strategies"]
    palette = {s: labels.STRATEGY_COLOURS.get(s, "grey") for s in strategies}
    order = [FAMILY_LABELS[f] for f in robustness_tests.FAMILIES]
    n_cols = min(len(conditions), 4)
    n_rows = -(-len(conditions) // n_cols)
    fig, axes = plt.subplots(
        n_rows,
        n_cols,
        # at least 7 in: the legend's row of strategies and its title, for one condition
        figsize=(max(3.4 * n_cols, 7.0), 3.0 * n_rows + 1.2),
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    for ax, ablate in zip(axes.flat, conditions, strict=False):
        _panel(
            ax,
            fractions[fractions["ablate"] == ablate],
            labels.condition_of(meta, ablate),
            order,
            strategies,
            palette,
        )
    for ax in list(axes.flat)[len(conditions) :]:
        ax.set_visible(False)
    fig.legend(
        handles=[
            plt.Line2D([], [], color=palette[s], marker="o", linestyle="none", label=s)
            for s in strategies
        ],
        loc="outside upper center",
        ncols=len(strategies),
        title=fitted(
            fig,
            f"{labels.setting_label(meta)}: each run's best gait tested after evolution\n"
            "one dot per seed (a leg failed: median over the failed legs), bar at the median "
            "over seeds",
            fontsize="medium",
        ),
    )
    provenance_footer(fig, meta)
    return fig


def write_figures(summaries: Sequence[Summary], out: Path) -> list[Path]:
    """``out/{engine}/{fitness}/robustness.{pdf,png}`` for each setting's summary."""
    written = []
    with sns.axes_style("whitegrid"), sns.plotting_context("paper"):
        for rows, meta in summaries:
            folder = Path(out).joinpath(*labels.setting_folder(meta))
            folder.mkdir(parents=True, exist_ok=True)
            written += output.save_figure(robustness_figure(rows, meta), folder, FIGURE_STEM)
    return written


def _panel(ax, one: pd.DataFrame, title: str, order, strategies, palette) -> None:
    """One condition's panel: a dot per run and a bar at the median, per family and strategy."""
    output.dots_and_bars(
        ax,
        one,
        x="family_label",
        y="fraction_kept",
        order=order,
        strategies=strategies,
        palette=palette,
        estimator="median",
        jitter=0.12,
        size=4,
        markersize=14,
    )
    ax.axhline(1.0, color="grey", lw=0.8, ls="--", zorder=0)
    ax.set_title(title, fontsize="medium")
    ax.set_xlabel("")
    ax.set_ylabel("fraction of own fitness kept")
    ax.tick_params(axis="x", labelsize="x-small")
