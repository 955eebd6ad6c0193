"""Figures from the summaries (``data/summary/{engine}/{fitness}/{scale}/``) only; each as PDF and
PNG.

For each setting (engine and fitness), in the output folder's ``{engine}/{fitness}/``: the mean
and the maximum fitness over time per condition (the paper's figures; mean over seeds with its
95 % t-based band), both for all conditions in ``summary-grid``, the best fitness at the common
evaluation count per seed (``final-best``) and A12 of decentralized against each other strategy
over the budget (``decentralized-vs-others``). With two settings or more, the comparison side by
side in the output folder itself, named for the axes on which the settings differ
(``engines-``, ``fitnesses-``). Every file: ``docs/pipeline.md``, "Figures".

``ablate`` is ``none`` or the disabled leg's index. The x axis is effective generations
(evaluations / 50) so that strategies with generations of different sizes line up. Every figure
states its engine, fitness, scale, seeds, budget and window.

Command line (what the Snakemake rule ``figures`` calls); ``--curves``, ``--finals`` and
``--meta`` take one file per setting, in the same order::

    python -m hexapod_ga.report.figures.fitness_figures \\
        --curves data/summary/pybullet/paper/demo/curves.parquet \\
        --finals data/summary/pybullet/paper/demo/finals.parquet \\
        --meta data/summary/pybullet/paper/demo/meta.json --out reports/figures
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402

from hexapod_ga.report import command_line, labels, output  # noqa: E402
from hexapod_ga.report.figures import lead, legs
from hexapod_ga.report.figures.provenance import fitted, provenance_footer
from hexapod_ga.report.statistics import leg_counts, plan, stats  # noqa: E402


class Metric(NamedTuple):
    stem: str  # of the file name
    title: str
    ylabel: str
    short: str  # y label in the grid


METRICS: dict[str, Metric] = {  # by curve column
    "fitness_mean": Metric(
        "mean-fitness",
        "Mean fitness over time",
        "mean fitness of the generation (m)",
        "mean fitness (m)",
    ),
    "fitness_max": Metric(
        "max-fitness",
        "Maximum fitness over time",
        "best fitness of the generation (m)",
        "maximum fitness (m)",
    ),
}
XLABEL = labels.GENERATIONS_AXIS
CONFIDENCE = 0.95
COMPARISON_STEMS = ("final-best", "max-fitness")  # of the side-by-side figures of settings
# No dates in the files: the same summary gives the same bytes.

# One setting's summary: curves.parquet, finals.parquet, meta.json.
Summary = tuple[pd.DataFrame, pd.DataFrame, dict]


def seed_matrix(
    curves: pd.DataFrame, column: str, per_generation: int
) -> tuple[np.ndarray, np.ndarray]:
    """One strategy's and condition's curves as ``(x, values)``.

    Args:
        curves: rows of one (strategy, ablate), columns ``seed``, ``evaluations``, ``column``.
        column: the curve to take.
        per_generation: evaluations in one effective generation (50).

    Returns:
        ``x``, shape ``(points,)``: effective generations done (evaluations / 50); ``values``,
        shape ``(seeds, points)``, NaN where a seed has no value.
    """
    table = curves.pivot_table(index="seed", columns="evaluations", values=column, aggfunc="first")
    x = table.columns.to_numpy(dtype=float) / per_generation
    return x, table.to_numpy(dtype=float)


def draw_curves(ax: plt.Axes, curves: pd.DataFrame, ablate: str, column: str, meta: dict) -> None:
    """One line per strategy with its confidence band, for one condition."""
    rows = curves[curves["ablate"] == ablate]
    for strategy in labels.ordered(rows["strategy"], labels.STRATEGIES):
        one = rows[rows["strategy"] == strategy]
        x, values = seed_matrix(one, column, meta["effective_generation"])
        band = stats.mean_confidence_interval(values, CONFIDENCE)
        colour = labels.STRATEGY_COLOURS.get(strategy)
        n = int(band.n.max()) if band.n.size else 0
        ax.plot(x, band.mean, color=colour, lw=1.4, label=f"{strategy} (n={n})")
        # fitness is a distance, never negative: a t-band over 2 seeds (t = 12.7) can reach far
        # below 0; draw it from 0 up
        ax.fill_between(x, np.maximum(band.low, 0.0), band.high, color=colour, alpha=0.2, lw=0)
    ax.set_xlabel(XLABEL)
    ax.set_ylabel(METRICS[column].ylabel)
    ax.set_xlim(left=0)


def condition_figure(curves: pd.DataFrame, ablate: str, column: str, meta: dict) -> plt.Figure:
    """The paper's figure for one condition: mean or maximum fitness over time."""
    fig, ax = plt.subplots(figsize=(8.0, 4.0), layout="constrained")
    draw_curves(ax, curves, ablate, column, meta)
    title = (
        f"{METRICS[column].title} in {labels.setting_label(meta)} "
        f"({labels.condition_of(meta, ablate)})"
    )
    fig.suptitle(fitted(fig, title))
    # beside the axes, not on them: the bands of 2 seeds fill most of the plot
    ax.legend(
        title=f"strategy; mean and\n{CONFIDENCE:.0%} CI over seeds",
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
    )
    provenance_footer(fig, meta)
    return fig


def summary_grid(curves: pd.DataFrame, meta: dict) -> plt.Figure:
    """Mean (top row) and maximum (bottom row) fitness for every condition."""
    conditions = meta["conditions"]
    fig, axes = plt.subplots(
        2,
        len(conditions),
        figsize=(_grid_width(len(conditions)), 5.6),
        sharex=True,
        sharey="row",
        squeeze=False,
        layout="constrained",
    )
    for col, ablate in enumerate(conditions):
        for row, column in enumerate(METRICS):
            ax = axes[row, col]
            draw_curves(ax, curves, ablate, column, meta)
            ax.set_title(
                labels.condition_of(meta, ablate) if row == 0 else "",
                fontsize="medium",
            )
            # once, under the first column: one a panel runs into the next panel's
            ax.set_xlabel(XLABEL if (row, col) == (len(METRICS) - 1, 0) else "")
            ax.set_ylabel(METRICS[column].short if col == 0 else "")
    _strategy_legend(fig, axes[0, 0], f"mean and {CONFIDENCE:.0%} t-CI over seeds")
    provenance_footer(fig, meta)
    return fig


def draw_final_best(ax: plt.Axes, finals: pd.DataFrame, meta: dict, legend: bool = True) -> None:
    """One dot per seed and a bar at the mean, per condition and strategy, on one axes."""
    frame = finals.assign(condition=[labels.condition_of(meta, a) for a in finals["ablate"]])
    order = [labels.condition_of(meta, a) for a in meta["conditions"]]
    strategies = meta["strategies"]
    palette = {s: labels.STRATEGY_COLOURS.get(s, "grey") for s in strategies}
    output.dots_and_bars(
        ax,
        frame,
        x="condition",
        y="best_fitness_common",
        order=order,
        strategies=strategies,
        palette=palette,
        jitter=0.15,
        size=5,
        markersize=16,
        legend=legend,
    )
    ax.set_xlabel("")
    ax.set_ylabel("best fitness (m)")
    ax.tick_params(axis="x", labelrotation=20)
    if legend:
        ax.legend(title="strategy (one dot per seed)")


def final_best_figure(finals: pd.DataFrame, meta: dict) -> plt.Figure:
    """Best fitness at the common evaluation count: one dot per seed, per condition and strategy."""
    n_conditions = len(meta["conditions"])
    # at least 5 in: the legend, the title and the footer of a sweep of one condition
    fig, ax = plt.subplots(figsize=(max(1.3 * n_conditions + 2.0, 5.0), 4.6), layout="constrained")
    draw_final_best(ax, finals, meta)
    title = (
        f"{labels.setting_label(meta)}: best fitness after "
        f"{meta['common_evaluations']:,} evaluations ({meta['common_generations']} effective "
        "generations); bar: mean over seeds"
    )
    fig.suptitle(fitted(fig, title))
    provenance_footer(fig, meta)
    return fig


def comparison_final_best_figure(summaries: Sequence[Summary]) -> plt.Figure:
    """``final-best`` of each setting side by side: one panel column per setting, titled by what
    differs between them (the engine, the fitness or both).

    Each panel has its own y axis: the engines need not walk the robot equally far, nor do the
    fitnesses score it alike, and the comparison is of the strategies' order within each.
    """
    axes_named = labels.varying_axes(meta for _, _, meta in summaries)
    n_conditions = max(len(meta["conditions"]) for _, _, meta in summaries)
    fig, axes = plt.subplots(
        1,
        len(summaries),
        # at least 4.2 in a panel, so that a sweep of few conditions keeps its titles apart
        figsize=(len(summaries) * max(1.1 * n_conditions + 1.2, 4.2), 4.8),
        squeeze=False,
        layout="constrained",
    )
    for ax, (_, finals, meta) in zip(axes[0], summaries, strict=True):
        draw_final_best(ax, finals, meta, legend=False)
        ax.set_title(
            f"{labels.setting_label(meta, axes_named)}:\nafter {meta['common_evaluations']:,} "
            f"evaluations ({meta['common_generations']} effective generations)",
            fontsize="medium",
        )
    strategies = labels.ordered(
        [s for _, _, meta in summaries for s in meta["strategies"]], labels.STRATEGIES
    )
    fig.legend(
        handles=[_dot(labels.STRATEGY_COLOURS.get(s, "grey"), s) for s in strategies],
        loc="outside upper center",
        ncols=len(strategies),
        title="Best fitness per condition and strategy: one dot per seed, bar at the mean",
    )
    provenance_footer(fig, *(meta for _, _, meta in summaries))
    return fig


def comparison_max_fitness_figure(summaries: Sequence[Summary]) -> plt.Figure:
    """Maximum fitness over time under each setting: one row per setting, one column per
    condition (each row its own y axis)."""
    axes_named = labels.varying_axes(meta for _, _, meta in summaries)
    conditions = labels.ordered(
        [a for _, _, meta in summaries for a in meta["conditions"]], labels.CONDITIONS
    )
    fig, axes = plt.subplots(
        len(summaries),
        len(conditions),
        figsize=(_grid_width(len(conditions)), 2.8 * len(summaries) + 0.8),
        sharex=True,
        sharey="row",
        squeeze=False,
        layout="constrained",
    )
    column = "fitness_max"
    for row, (curves, _, meta) in enumerate(summaries):
        for col, ablate in enumerate(conditions):
            ax = axes[row, col]
            draw_curves(ax, curves, ablate, column, meta)
            # a leg index names another leg at another leg count: then every row says which
            titled = row == 0 or "legs" in axes_named
            title = labels.condition_of(meta, ablate) if titled else ""
            ax.set_title(title, fontsize="medium")
            ax.set_xlabel(XLABEL if (row, col) == (len(summaries) - 1, 0) else "")
            name = labels.setting_label(meta, axes_named)
            ax.set_ylabel(f"{name}\n{METRICS[column].short}" if col == 0 else "")
    _strategy_legend(
        fig,
        axes[0, 0],
        f"{METRICS[column].title} under each "
        f"{' and '.join(labels.AXIS_NOUNS[axis] for axis in axes_named)}: mean and "
        f"{CONFIDENCE:.0%} t-CI over seeds",
    )
    provenance_footer(fig, *(meta for _, _, meta in summaries))
    return fig


def _strategy_legend(fig: plt.Figure, ax: plt.Axes, title: str) -> None:
    """One legend above the figure: the strategies of ``ax``, without their seed counts."""
    handles, names = ax.get_legend_handles_labels()
    fig.legend(
        handles,
        [name.split(" (n=")[0] for name in names],
        loc="outside upper center",
        ncols=len(names),
        title=title,
    )


def figure_set(curves: pd.DataFrame, finals: pd.DataFrame, meta: dict) -> dict[str, Any]:
    """Every figure, by file stem, as callables that draw it (so one is open at a time)."""
    figures: dict[str, Any] = {}
    for ablate in meta["conditions"]:
        for column, metric in METRICS.items():
            figures[f"{metric.stem}_ablate-{ablate}"] = (
                condition_figure,
                (curves, ablate, column, meta),
            )
    figures["summary-grid"] = (summary_grid, (curves, meta))
    figures["final-best"] = (final_best_figure, (finals, meta))
    if plan.DECENTRALIZED in meta["strategies"] and plan.opponents(meta):
        figures[lead.FIGURE_STEM] = (decentralized_vs_others_figure, (curves, meta))
    return figures


def decentralized_vs_others_figure(curves: pd.DataFrame, meta: dict) -> plt.Figure:
    """The paper's two claims over the whole budget (:func:`lead.comparison_figure`)."""
    fig = lead.comparison_figure(curves, meta)
    provenance_footer(fig, meta)
    return fig


def legs_figure(group: leg_counts.LegCounts) -> plt.Figure:
    """Best fitness against the number of legs (:func:`legs.figure`), with its footer."""
    fig = legs.figure(group)
    provenance_footer(fig, *group.metas)
    return fig


def comparison_prefix(metas: Sequence[dict]) -> str:
    """``engines-``, ``fitnesses-`` or ``engines-fitnesses-``: the axes the settings differ on."""
    return "".join(f"{labels.AXIS_PLURALS[axis]}-" for axis in labels.varying_axes(metas))


def comparison_set(summaries: Sequence[Summary]) -> dict[str, Any]:
    """The side-by-side figures of two or more settings, by file stem (none for one)."""
    if len(summaries) < 2:
        return {}
    prefix = comparison_prefix([meta for _, _, meta in summaries])
    draw = (comparison_final_best_figure, comparison_max_fitness_figure)
    return {
        f"{prefix}{stem}": (figure, (summaries,))
        for stem, figure in zip(COMPARISON_STEMS, draw, strict=True)
    }


def write_figures(summaries: Sequence[Summary], out: Path) -> list[Path]:
    """Draw every figure (each file written atomically); return the files.

    Args:
        summaries: each setting's ``(curves, finals, meta)``, in the order shown.
        out: the folder: each setting's figures go to ``out/{engine}/{fitness}/``, the
            comparison of two settings or more to ``out`` itself.
    """
    out = Path(out)
    sets = [
        (out.joinpath(*labels.setting_folder(meta)), figure_set(curves, finals, meta))
        for curves, finals, meta in summaries
    ]
    sets.append((out, comparison_set(summaries)))
    for group in leg_counts.leg_counts(summaries):
        folder = out / group.engine / group.fitness  # the six-legged setting's folder
        sets.append((folder, {legs.FIGURE_STEM: (legs_figure, (group,))}))
    written = []
    with sns.axes_style("whitegrid"), sns.plotting_context("paper"):
        for folder, figures in sets:
            folder.mkdir(parents=True, exist_ok=True)
            for stem, (draw, args) in figures.items():
                fig = draw(*args)
                written += output.save_figure(fig, folder, stem)
    return written


def _grid_width(n_conditions: int) -> float:
    """Inches for a column per condition: 2.6 each, and at least 8.5 in all, so that the legend,
    the footer and the x labels of a sweep of few conditions fit."""
    return max(2.6 * n_conditions, 8.5)


def _dot(colour: str, label: str) -> plt.Line2D:
    return plt.Line2D([], [], color=colour, marker="o", linestyle="none", label=label)


def main(argv: Sequence[str] | None = None) -> None:
    summaries, args = command_line.summaries_from_command_line(
        "python -m hexapod_ga.report.figures.fitness_figures",
        __doc__.split("\n\n")[0],
        "folder to draw into",
        argv,
    )
    out = args.out
    written = write_figures(summaries, out)
    settings = "; ".join(labels.setting_label(meta) for _, _, meta in summaries)
    print(f"wrote {len(written)} files to {out} ({settings})")


if __name__ == "__main__":
    main()
