"""The recovery figure of a damaged setting (``docs/damage.md``):
``{figures}/{engine}/{fitness}[/legs-N]/damage-1-locked-at-600/recovery.{pdf,png}``.

Best fitness so far against evaluations, one panel per condition: for each strategy the mean
over seeds (a solid line in the strategy's colour) with the band from the lowest to the highest
run, its undamaged twin's mean dashed in the same colour, the damage a vertical line. At the
damage each curve drops to the mean of its runs' best gait scored again with the leg failed (a
triangle), where the best so far restarts. The numbers are the summaries' only
(:mod:`summaries.damaged_settings`; the table is :mod:`tables.recovery_table`).

Command line (what the Snakemake rule ``figures`` calls), every setting of the sweep, one file
per setting for each of ``--curves``, ``--finals`` and ``--meta`` in the same order::

    python -m hexapod_ga.report.figures.recovery_figure \\
        --curves data/summary/pybullet/walking/window/curves.parquet \\
        data/summary/pybullet/walking/window/damage-1-locked-at-600/curves.parquet \\
        --finals ... --meta ... --figures reports/figures
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib
import matplotlib.patches

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402

from hexapod_ga.config.usage import UsageError, refuse  # noqa: E402
from hexapod_ga.report import command_line, labels, output  # noqa: E402
from hexapod_ga.report.figures.provenance import provenance_footer  # noqa: E402
from hexapod_ga.report.summaries import damaged_settings  # noqa: E402
from hexapod_ga.report.summaries.damaged_settings import DamagedSetting  # noqa: E402

PROG = "python -m hexapod_ga.report.figures.recovery_figure"
FIGURE_STEM = "recovery"
BAND = "lowest to highest run"  # what the band around each mean spans
UNDAMAGED = "undamaged"  # the twin's line is labelled "{strategy}, undamaged"
LEGEND_TITLE = (
    "best so far, mean over seeds;\nband: its runs' lowest to highest;\ndashed: the same "
    "strategy undamaged;\ntriangle: the best gait so far\nscored again with the leg failed"
)


def damaged_curve(
    curves: pd.DataFrame, finals: pd.DataFrame, strategy: str, ablate: str, at: int
) -> tuple[np.ndarray, np.ndarray]:
    """One strategy's damaged runs as ``(x, values)``: evaluations ``(points,)`` and best so far
    ``(seeds, points)``, with a point at the damage itself after the one before it (each run's
    ``at_damage``), so that a curve drops where the leg fails. Seeds in order."""
    chosen = curves[(curves["strategy"] == strategy) & (curves["ablate"] == ablate)]
    wide = chosen.pivot_table(index="seed", columns="evaluations", values="best_so_far")
    runs = finals[(finals["strategy"] == strategy) & (finals["ablate"] == ablate)]
    restart = runs.set_index("seed")["at_damage"].reindex(wide.index).to_numpy(dtype=float)
    x = wide.columns.to_numpy(dtype=float)
    before = int(np.searchsorted(x, at, side="right"))
    values = np.insert(wide.to_numpy(dtype=float), before, restart, axis=1)
    return np.insert(x, before, at), values


def twin_curve(curves: pd.DataFrame, strategy: str, ablate: str) -> pd.Series:
    """The twin's mean best so far over seeds by evaluations."""
    chosen = curves[(curves["strategy"] == strategy) & (curves["ablate"] == ablate)]
    return chosen.groupby("evaluations")["best_so_far"].mean()


def recovery_figure(setting: DamagedSetting) -> plt.Figure:
    """One panel per condition of the damaged setting (see the module's docstring)."""
    _, _, meta = setting.damaged
    conditions = meta["conditions"]
    fig, axes = plt.subplots(
        1,
        len(conditions),
        figsize=(5.6 * len(conditions) + 2.8, 4.8),
        squeeze=False,
        sharey=True,
        layout="constrained",
    )
    for ax, ablate in zip(axes.flat, conditions, strict=True):
        _panel(ax, setting, ablate)
        if len(conditions) > 1:
            ax.set_title(labels.condition_of(meta, ablate), fontsize="medium")
    fig.suptitle(damaged_settings.heading(meta), fontsize="medium")
    fig.legend(
        handles=_legend_handles(meta["strategies"]),
        loc="outside right center",
        fontsize="small",
        title=LEGEND_TITLE,
        title_fontsize="small",
        alignment="left",
    )
    provenance_footer(fig, meta)
    return fig


def _panel(ax: plt.Axes, setting: DamagedSetting, ablate: str) -> None:
    curves, finals, meta = setting.damaged
    at = int(meta["damage"]["at"])
    for strategy in meta["strategies"]:
        colour = labels.STRATEGY_COLOURS.get(strategy, "grey")
        x, values = damaged_curve(curves, finals, strategy, ablate, at)
        if not values.size:
            continue
        with np.errstate(all="ignore"):
            mean = np.nanmean(values, axis=0)
            ax.fill_between(
                x, np.nanmin(values, axis=0), np.nanmax(values, axis=0), color=colour, alpha=0.15
            )
        ax.plot(x, mean, color=colour, lw=1.6, label=strategy)
        twin = twin_curve(setting.twin[0], strategy, ablate)
        if len(twin):
            label = f"{strategy}, {UNDAMAGED}"
            ax.plot(twin.index, twin.to_numpy(), color=colour, lw=1.0, ls="--", label=label)
        restart = float(np.nanmean(values[:, int(np.searchsorted(x, at, side="right")) - 1]))
        ax.plot([at], [restart], color=colour, marker="v", ls="none", label="_at damage")
    ax.axvline(at, color="black", lw=0.8, ls=":", label="leg fails")
    ax.set_xlabel("evaluations")
    ax.set_ylabel("best fitness so far (m)")
    ax.set_xlim(0, int(meta["budget"]))


def _legend_handles(strategies: Sequence[str]) -> list:
    """A solid line per strategy, then what the dashes, band, triangle and dotted line mean."""
    grey = "grey"
    handles = [
        plt.Line2D([], [], color=labels.STRATEGY_COLOURS.get(s, grey), lw=1.6, label=s)
        for s in strategies
    ]
    return handles + [
        plt.Line2D([], [], color=grey, lw=1.0, ls="--", label=f"{UNDAMAGED} (mean)"),
        matplotlib.patches.Patch(color=grey, alpha=0.3, label=BAND),
        plt.Line2D([], [], color=grey, marker="v", ls="none", label="with the leg failed"),
        plt.Line2D([], [], color="black", lw=0.8, ls=":", label="leg fails"),
    ]


def write_recovery_figures(summaries: Sequence[damaged_settings.Summary], out: Path) -> list[Path]:
    """``out/{engine}/{fitness}[/legs-N]/damage-.../recovery.{pdf,png}`` for each damaged
    setting among ``summaries`` (every setting of a sweep: each damaged one with its twin).

    Raises:
        UsageError: no damaged setting, or one without its twin.
    """
    written = []
    with sns.axes_style("whitegrid"), sns.plotting_context("paper"):
        for setting in damaged_settings.damaged_settings(summaries):
            folder = Path(out).joinpath(*damaged_settings.figure_folder(setting.damaged[2]))
            folder.mkdir(parents=True, exist_ok=True)
            written += output.save_figure(recovery_figure(setting), folder, FIGURE_STEM)
    return written


def main(argv: Sequence[str] | None = None) -> None:
    summaries, args = command_line.summaries_from_command_line(
        PROG,
        __doc__.split("\n\n")[0],
        "folder to draw into ({engine}/{fitness}/damage-.../recovery.*)",
        argv,
        out_flag="--figures",
    )
    try:
        written = write_recovery_figures(summaries, args.out)
    except UsageError as error:
        refuse(PROG, error)
    print(f"wrote {len(written)} files to {args.out}")


if __name__ == "__main__":
    main()
