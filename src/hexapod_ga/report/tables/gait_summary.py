"""Gaits of the runs' best gaits: footfall diagrams, ``gaits.tex`` and ``gaits.parquet``.

Reads only what ``python -m hexapod_ga.replay`` leaves in each run folder: ``gait.parquet`` (the
run's wildcards, engine first, and its gait's measures, ``hexapod_ga.replay.gait_measures``) and
``contacts.parquet`` (its foot contacts per control step); nothing is simulated here. The run's
fitness (Hydra's ``fitness.name``) is ``gait.parquet``'s ``fitness_name`` where it has one, else
the run's ``manifest.json``'s; its column is ``fitness_name`` because ``gait.parquet``'s
``fitness`` is the replayed fitness in metres. Runs of several settings (engines, fitnesses) may
be read together: the table then has one block of rows per setting.

The fall measures (``airborne_fraction``, ``max_tilt_deg``, ``fell``) are tabulated where
``gait.parquet`` has them (replays of this version on; empty cells for older replays), after
the speed (``speed``: the replayed fitness over the replay's duration, m/s).

========================================================  ======================================
output                                                    what
========================================================  ======================================
``{figures}/footfall_{engine}_{fitness}_{scale}_          per run: legs (``robot.leg_label``)
{strategy}_ablate-{ablate}_seed-{seed}.{pdf,png}``        down, time across, a bar while the foot
                                                          is on the ground, coloured by tripod;
                                                          the disabled leg hatched and labelled
``--table`` (``gaits.tex``)                               booktabs: one row per condition (per
                                                          setting), per strategy the tripod
                                                          index, mean duty factor and stride
                                                          frequency, mean +- s.d. over seeds;
                                                          below, likewise, the speed, the
                                                          airborne fraction, the largest tilt
                                                          and how many seeds' best gaits fell
``--parquet`` (``gaits.parquet``)                         the table's numbers: one row per
                                                          engine, fitness, condition and
                                                          strategy,
                                                          ``{measure}_mean``, ``_sd`` (ddof 1),
                                                          ``_n``
========================================================  ======================================

Command line (for a Snakemake rule)::

    python -m hexapod_ga.report.tables.gait_summary \\
        --runs data/runs/pybullet/paper/demo/*/ablate-*/seed-* \\
        --figures reports/figures/gaits --table reports/gaits.tex \\
        --parquet data/summary/pybullet/paper/demo/gaits.parquet

``--runs-file FILE`` reads the run folders from a file instead, one a line; ``--summary-in GAITS
CONTACTS``, once per setting, reads gaits summaries written by ``--summary-out``. ``--figures``,
``--table`` and ``--parquet`` may be given apart, so that the figures job and the table and
summary rules each call only their part.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from hexapod_ga.config import robot
from hexapod_ga.config.usage import refuse
from hexapod_ga.replay import gait_measures
from hexapod_ga.report import labels, output
from hexapod_ga.report.figures.footfalls import FITNESS_NAME, write_footfall_figures
from hexapod_ga.report.summaries import gait_runs
from hexapod_ga.report.summaries.gait_runs import (
    in_run_order,
    read_runs,
    read_summaries,
    write_summary,
)
from hexapod_ga.runfolder import atomic, layout

# What `hexapod_ga.replay.best_gait` writes in each run folder (names kept in hexapod_ga.runfolder)
GAIT, CONTACTS = layout.GAIT_PARQUET, layout.CONTACTS
# Table columns: (gait.parquet column, header, format, with s.d.); the s.d. of the duty factor
# and the stride frequency are in gaits.parquet only, so that three strategies fit the page.
MEASURES: tuple[tuple[str, str, str, bool], ...] = (
    ("tripod_index", r"$T$", "{:.2f}", True),
    ("mean_duty_factor", r"$\beta$", "{:.2f}", False),
    ("stride_frequency", r"$f_s$", "{:.2f}", False),
)
# How fast the runs went and how they fell (hexapod_ga.replay.best_gait, with the walking
# fitness's fall rule), where gait.parquet has them: (column, header, format). `speed` is
# derived: the replayed fitness over the replay's duration, which stops at a fall under the
# walking fitness. `fell` is a bool, shown as the seeds that fell of those replayed.
SPEED = "speed"
FALL_MEASURES: tuple[tuple[str, str, str], ...] = (
    (SPEED, r"m/s", "{:.2f}"),
    ("airborne_fraction", r"air", "{:.2f}"),
    ("max_tilt_deg", r"tilt ($^\circ$)", "{:.0f}"),
    ("fell", r"fell", "{}"),
)


# -- the table ----------------------------------------------------------------------------
def _fall_columns(frame: pd.DataFrame) -> list[str]:
    """The fall measures the replays recorded (none for replays from before them), the speed
    first where they have it."""
    recorded = [column for column, *_ in FALL_MEASURES if column != SPEED and column in frame]
    if not recorded or not {"fitness", "duration"} <= set(frame):
        return recorded
    return [SPEED, *recorded]


def _values(runs: pd.DataFrame, column: str) -> np.ndarray:
    """A measure's values over ``runs``, NaN where a run lacks it."""
    if column == SPEED:
        return (runs["fitness"].astype(float) / runs["duration"].astype(float)).to_numpy()
    # a bool column with gaps (older replays) reads as object: None -> NaN
    return pd.to_numeric(runs[column], errors="coerce").to_numpy(dtype=float)


def summary(frame: pd.DataFrame) -> pd.DataFrame:
    """One row per engine, fitness, condition and strategy (canonical order):
    ``{measure}_mean/_sd/_n`` of the gait measures, and of the fall measures the replays have.

    Means and s.d. (ddof 1) over the seeds whose value is finite; ``_n`` counts them. For
    ``fell`` the mean is the fraction of those seeds whose best gait fell.
    """
    measures = [column for column, *_ in MEASURES] + _fall_columns(frame)
    rows = []
    for setting in gait_runs.settings_of(frame):
        of_setting = gait_runs.rows_of_setting(frame, setting)
        for ablate in labels.ordered(of_setting["ablate"], labels.CONDITIONS):
            for strategy in labels.ordered(of_setting["strategy"], labels.STRATEGIES):
                chosen = (of_setting["ablate"] == ablate) & (of_setting["strategy"] == strategy)
                runs = of_setting[chosen]
                if runs.empty:
                    continue
                # `legs` and `damage` only where a frame names them: a six-legged, undamaged
                # summary keeps its columns
                named = dict(zip(gait_runs.SETTING_COLUMNS, setting, strict=True))
                row: dict[str, object] = {
                    **{
                        k: v
                        for k, v in named.items()
                        if k in gait_runs.SETTING_COLUMNS[:2] or k in frame
                    },
                    "ablate": ablate,
                    "strategy": strategy,
                    "seeds": int(runs["seed"].nunique()),
                }
                for column in measures:
                    values = _values(runs, column)
                    values = values[np.isfinite(values)]
                    row[f"{column}_mean"] = values.mean() if values.size else np.nan
                    row[f"{column}_sd"] = values.std(ddof=1) if values.size > 1 else np.nan
                    row[f"{column}_n"] = int(values.size)
                rows.append(row)
    return pd.DataFrame(rows)


def _cell(mean: float, sd: float, fmt: str) -> str:
    if not np.isfinite(mean):
        return "--"
    if not np.isfinite(sd):
        return f"${fmt.format(mean)}$"
    return f"${fmt.format(mean)} \\pm {fmt.format(sd)}$"


def _fell_cell(mean: float, n: int) -> str:
    """``1/2``: of the ``n`` seeds replayed, how many best gaits fell."""
    if not n or not np.isfinite(mean):
        return "--"
    return f"{round(mean * n)}/{n}"


def _tabular(
    table: pd.DataFrame,
    strategies: list[str],
    measures: list[tuple],
    cell: Callable[..., str],
    axes: list[str],
) -> dict[str, list[str]]:
    """One booktabs tabular of ``measures`` per strategy, a block of rows per setting (named by
    the setting ``axes`` that differ); ``cell(row, *measure)`` writes a cell."""
    k = len(measures)
    head2 = ["condition"] + [header for _, header, *_ in measures] * len(strategies)
    body = []
    settings = gait_runs.settings_of(table)
    for i, setting in enumerate(settings):
        of_setting = gait_runs.rows_of_setting(table, setting)
        if len(settings) > 1:
            body += [r"\midrule"] if i else []
            name = labels.setting_label(dict(zip(labels.SETTING_AXES, setting, strict=True)), axes)
            body.append(rf"\multicolumn{{{len(head2)}}}{{l}}{{\textbf{{{name}}}}} \\")
        for ablate in labels.ordered(of_setting["ablate"], labels.CONDITIONS):
            cells = [labels.condition_label(ablate, setting[2], setting[3])]  # legs, damage
            for strategy in strategies:
                chosen = (of_setting["ablate"] == ablate) & (of_setting["strategy"] == strategy)
                match = of_setting[chosen]
                for measure in measures:
                    cells.append("--" if match.empty else cell(match.iloc[0], *measure))
            body.append(" & ".join(cells) + r" \\")
    return {
        "columns": "l" + "r" * (k * len(strategies)),
        "head1": [""] + [rf"\multicolumn{{{k}}}{{c}}{{{s}}}" for s in strategies],
        "rules": [
            rf"\cmidrule(lr){{{2 + k * i}-{1 + k * (i + 1)}}}" for i in range(len(strategies))
        ],
        "head2": head2,
        "body": body,
    }


def _gait_cell(r: pd.Series, column: str, _header: str, fmt: str, with_sd: bool) -> str:
    return _cell(r[f"{column}_mean"], r[f"{column}_sd"] if with_sd else np.nan, fmt)


def _fall_cell_of(r: pd.Series, column: str, _header: str, fmt: str) -> str:
    if f"{column}_mean" not in r:
        return "--"
    if column == "fell":
        return _fell_cell(r["fell_mean"], int(r["fell_n"]))
    return _cell(r[f"{column}_mean"], np.nan, fmt)


def to_latex(table: pd.DataFrame, frame: pd.DataFrame) -> str:
    """``gaits.tex``: a booktabs ``table`` (see the module's table); below the gait measures, a
    second tabular of the fall measures where the replays have them."""
    strategies = labels.ordered(table["strategy"], labels.STRATEGIES)
    settings = [
        dict(zip(labels.SETTING_AXES, s, strict=True)) for s in gait_runs.settings_of(table)
    ]
    axes = labels.varying_axes(settings)
    gait = _tabular(table, strategies, list(MEASURES), _gait_cell, axes)
    falls = _fall_columns(frame)
    extra = []
    if falls:
        shown = [m for m in FALL_MEASURES if m[0] in falls]
        extra.append(
            output.booktabs_tabular(**_tabular(table, strategies, shown, _fall_cell_of, axes))
        )
    return output.booktabs_table(
        caption=_caption(frame, falls),
        label="tab:gaits",
        tabcolsep="2.5pt",
        **gait,
        more=extra,
    )


def _index_text(legs: pd.Series) -> str:
    """The caption's words on $T$: the tripod index on six legs, the alternation index with
    each leg count's sets otherwise (docs/gaits.md)."""
    if set(legs) == {labels.SIX_LEGS}:
        return (
            "tripod index $T$ (1: the tripods \\{RP, RA, LM\\} and \\{RM, LP, LA\\} "
            "alternate exactly; 0: no tripod, e.g.\\ all legs in phase or no rhythm;"
        )
    sets = "; ".join(
        " and ".join(
            "\\{" + ", ".join(mantis.leg_names[leg] for leg in one) + "\\}"
            for one in mantis.alternating_sets
        )
        + f" on {mantis.legs} legs"
        for mantis in (robot.mantis(int(n)) for n in sorted(set(legs), key=int))
    )
    return (
        f"alternation index $T$ (1: the alternating sets {sets} alternate exactly; 0: no "
        "alternation, e.g.\\ all legs in phase or no rhythm;"
    )


def _caption(frame: pd.DataFrame, falls: Sequence[str] = ()) -> str:
    settings = [
        dict(zip(labels.SETTING_AXES, s, strict=True)) for s in gait_runs.settings_of(frame)
    ]
    engines = labels.ordered(frame["engine"], labels.ENGINES)
    fitnesses = labels.ordered(frame[FITNESS_NAME], labels.FITNESSES)
    blocks = " (one block of rows each)" if len(settings) > 1 else ""
    scales = ", ".join(sorted(frame["scale"].astype(str).unique()))
    seeds = labels.seeds_text(sorted(int(s) for s in frame["seed"].unique()))
    # A gait whose evaluation stopped at a fall (the walking fitness) is measured up to there.
    full = frame.groupby(frame["scale"].astype(str))["duration"].transform("max")
    windows = ", ".join(f"{w:g} s" for w in sorted(full.unique()))
    if (frame["duration"] < full).any():
        windows += " (a gait that fell is measured up to its fall)"
    text = (
        "Gaits of the best gait of each run, replayed: mean $\\pm$ s.d. over seeds of the "
        + _index_text(gait_runs.legs_column(frame))
        + " -- where the window holds fewer than "
        f"{gait_measures.MIN_CYCLES:g} CPG cycles), the mean duty factor $\\beta$ (fraction of the "
        "window a working foot is on the ground) and the stride frequency $f_s$ (Hz, from "
        "touchdown intervals; -- if no leg stepped twice), both means over seeds. A disabled "
        "leg is left out. "
    )
    if falls:
        described = {
            SPEED: "the speed (m/s): the fitness over the time it was scored in, up to a fall "
            "under the walking fitness",
            "airborne_fraction": "the fraction of the window's steps with all feet in the air "
            "(air)",
            "max_tilt_deg": "the largest tilt of the body from the vertical (tilt, degrees)",
            "fell": "how many of the seeds' best gaits fell (fell)",
        }
        text += (
            "Below, likewise: "
            + "; ".join(described[c] for c in falls)
            + "; means over seeds (-- where a replay did not record it). "
        )
    return text + (
        f"Engine {' and '.join(engines)}, fitness {' and '.join(fitnesses)}{blocks}, "
        f"scale {scales}, {seeds.replace('-', '--')}, window {windows}. "
        "Definitions: docs/gaits.md."
    )


def write_table(
    frame: pd.DataFrame, tex: Path | str | None = None, parquet: Path | str | None = None
) -> pd.DataFrame:
    """Write ``gaits.tex`` and/or ``gaits.parquet`` (atomic); return the table's frame. The
    runs are taken in the canonical order, so the numbers do not depend on the order read."""
    frame = in_run_order(frame)
    table = summary(frame)
    if tex is not None:
        Path(tex).parent.mkdir(parents=True, exist_ok=True)
        atomic.atomic_write_bytes(Path(tex), to_latex(table, frame).encode())
    if parquet is not None:
        Path(parquet).parent.mkdir(parents=True, exist_ok=True)
        atomic.atomic_write_parquet(Path(parquet), table)
    return table


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m hexapod_ga.report.tables.gait_summary", description=__doc__.split("\n\n")[0]
    )
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--runs", nargs="+", type=Path, help="run folders (replayed)")
    source.add_argument("--runs-file", type=Path, help="a file listing run folders, one a line")
    source.add_argument(
        "--summary-in",
        nargs=2,
        action="append",
        type=Path,
        metavar=("GAITS", "CONTACTS"),
        help="read a gaits summary written by --summary-out instead of run folders (once per "
        "engine)",
    )
    parser.add_argument(
        "--summary-out",
        nargs=2,
        type=Path,
        metavar=("GAITS", "CONTACTS"),
        help="write the gaits summary: one row per run, and all runs' contacts",
    )
    parser.add_argument("--figures", type=Path, help="folder for the footfall diagrams")
    parser.add_argument("--table", type=Path, help="gaits.tex to write")
    parser.add_argument("--parquet", type=Path, help="gaits.parquet (the table's numbers) to write")
    args = parser.parse_args(argv)
    if not any((args.figures, args.table, args.parquet, args.summary_out)):
        parser.error("nothing to do: give --summary-out, --figures, --table or --parquet")
    try:
        if args.summary_in is not None:
            frame, contacts = read_summaries(args.summary_in)
        else:
            if args.runs_file is not None:
                lines = args.runs_file.read_text().splitlines()
                run_dirs = [Path(line.strip()) for line in lines if line.strip()]
            else:
                run_dirs = args.runs
            frame, contacts = read_runs(run_dirs)
    except atomic.UnreadableRunFile as error:  # a run folder's file: one line, exit 2
        refuse("hexapod_ga.report.tables.gait_summary", error.as_usage())
    except ValueError as error:
        parser.error(str(error))
    if args.summary_out is not None:
        write_summary(frame, contacts, *args.summary_out)
        print(f"wrote {args.summary_out[0]} and {args.summary_out[1]} ({len(frame)} runs)")
    if args.figures is not None:
        figures = write_footfall_figures(frame, contacts, args.figures)
        print(f"wrote {len(figures)} footfall files in {args.figures}")
    if args.table is not None or args.parquet is not None:
        write_table(frame, args.table, args.parquet)
        written = " and ".join(str(p) for p in (args.table, args.parquet) if p is not None)
        print(f"wrote {written}")


if __name__ == "__main__":
    main()
