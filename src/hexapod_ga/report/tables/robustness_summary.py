"""How much of its fitness a best gait keeps after evolution: summary, figure, ``robustness.tex``.

Reads what ``python -m hexapod_ga.robustness`` leaves in each run folder (``robustness.parquet``:
one row per test of the run's best gait, ``hexapod_ga.replay.robustness_tests``) and the run's
manifest;
nothing is simulated here. The summary step reads every run of a setting (engine, fitness) and
scale once; the
figure and the table read only the summaries.

==================================  ==========================================================
output                              what
==================================  ==========================================================
``--summary-out PARQUET META``      every run's test rows (``robustness.parquet``, canonical
                                    order: strategy, condition, seed, the tests' order) and
                                    ``robustness.json``: engine, scale, fitness, seeds,
                                    strategies, conditions, budget, window, steps, how many
                                    runs reproduced best.json's fitness under their own
                                    settings, every run with its git commit
``--figures DIR``                   ``DIR/{engine}/{fitness}/robustness.{pdf,png}``: the
                                    fraction of its
                                    fitness each run's best gait keeps, per test family
                                    (x), strategies side by side, one dot per seed, one panel
                                    per condition
``--table FILE`` (``robustness.      booktabs: one row per test family (a block per setting),
tex``)                              per strategy the median over its runs of the fraction
                                    kept; decentralized vs coev: Mann-Whitney U p-value
                                    (Holm-corrected over the families) and Vargha-Delaney A12
==================================  ==========================================================

A run's value for a family (:func:`run_fractions`) is the median fraction kept over the family's
tests in that run: the one test of ``finer step`` and ``other engine``; the median of the two
frictions (their mean); for ``leg failed``, the median over every failed leg in both modes (12
tests, 10 with a leg already disabled). The table pools the runs of a strategy over all
conditions and seeds: one value per run, so that ``n`` is conditions x seeds.

Command lines (what the Snakemake rules call)::

    python -m hexapod_ga.report.tables.robustness_summary \\
        --engine pybullet --fitness paper --scale demo \\
        --summary-out data/summary/pybullet/paper/demo/robustness.parquet \\
        data/summary/pybullet/paper/demo/robustness.json RUN_DIR...
    python -m hexapod_ga.report.tables.robustness_summary \\
        --summary-in PARQUET META [--summary-in ...] \\
        [--table reports/robustness.tex] [--figures reports/figures]
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hexapod_ga.config.choices import LEG_COUNTS
from hexapod_ga.config.settings import SIX_LEGS
from hexapod_ga.config.usage import refuse
from hexapod_ga.replay import robustness_tests
from hexapod_ga.report import labels, output
from hexapod_ga.report.statistics import stats
from hexapod_ga.report.summaries import run_set
from hexapod_ga.report.summaries.robustness_runs import (
    Summary,
    read_summaries,
    run_fractions,
    summarise,
    write_summary,
)
from hexapod_ga.report.tables.table import COMPARED, add_comparison_columns
from hexapod_ga.runfolder import atomic


def results(rows: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """The table's numbers of one engine: one row per test family.

    Columns: ``engine``, ``family``; per strategy ``s``: ``{s}_median`` (over its runs of every
    condition and seed) and ``{s}_n`` (runs); ``p`` (two-sided Mann-Whitney U of decentralized
    against coev, their runs' values), ``p_holm`` (Holm over the families), ``a12``.
    """
    fractions = run_fractions(rows)
    table_rows, pairs = [], []
    for family in robustness_tests.FAMILIES:
        row: dict[str, Any] = {
            "engine": meta["engine"],
            "fitness": meta["fitness"],
            "family": family,
        }
        for strategy in meta["strategies"]:
            values = _sample(fractions, strategy, family)
            row[f"{strategy}_median"] = float(np.median(values)) if values.size else np.nan
            row[f"{strategy}_n"] = values.size
        a, b = (_sample(fractions, s, family) for s in COMPARED)
        row["a12"] = stats.vargha_delaney_a12(a, b)
        table_rows.append(row)
        pairs.append((a, b))
    return pd.DataFrame(table_rows).assign(**stats.location_tests(pairs).columns())


def _sample(fractions: pd.DataFrame, strategy: str, family: str) -> np.ndarray:
    chosen = (fractions["strategy"] == strategy) & (fractions["family"] == family)
    values = fractions.loc[chosen, "fraction_kept"].to_numpy(dtype=float)
    return values[np.isfinite(values)]


# -- the table ----------------------------------------------------------------------------
def to_latex(parts: Sequence[tuple[pd.DataFrame, dict]]) -> str:
    """``robustness.tex``: a booktabs table, one block of rows per setting if more than one.

    Args:
        parts: for each setting, its :func:`results` and its ``robustness.json``.
    """
    if not parts:
        raise ValueError("no robustness summaries to tabulate")
    metas = [meta for _, meta in parts]
    strategies = labels.ordered(
        [s for meta in metas for s in meta["strategies"]], labels.STRATEGIES
    )
    compare = all(s in strategies for s in COMPARED)
    columns = "l" + "r" * len(strategies) + ("rr" if compare else "")
    head1 = [""] + [rf"\multicolumn{{1}}{{c}}{{{s}}}" for s in strategies]
    head2 = ["test family"] + ["kept"] * len(strategies)
    rules = [rf"\cmidrule(lr){{{2 + i}-{2 + i}}}" for i in range(len(strategies))]
    if compare:
        add_comparison_columns(head1, head2, rules, first=2 + len(strategies))
    axes = labels.varying_axes(metas)
    body = output.block_rows(
        parts,
        heading=lambda meta: rf"\textbf{{{labels.setting_label(meta, axes)}}}",
        cells=lambda row: _row_cells(row, strategies, compare),
        width=len(head2),
    )
    return output.booktabs_table(
        caption=_caption(parts, compare) + labels.untested_note(table for table, _ in parts),
        label="tab:robustness",
        tabcolsep="4pt",
        columns=columns,
        head1=head1,
        rules=rules,
        head2=head2,
        body=body,
    )


def _row_cells(row: pd.Series, strategies: Sequence[str], compare: bool) -> list[str]:
    medians = {s: output.fixed(row.get(f"{s}_median", np.nan)) for s in strategies}
    best = output.largest(medians.values())
    cells = [row["family"]]
    for s in strategies:
        m = medians[s]
        cells.append("--" if m is None else (rf"$\mathbf{{{m}}}$" if m == best else f"${m}$"))
    if compare:
        cells += output.comparison_cells(row["p_holm"], row["a12"])
    return cells


def _caption(parts: Sequence[tuple[pd.DataFrame, dict]], compare: bool) -> str:
    text = (
        "Fraction of its own fitness each run's best gait keeps when simulated again after "
        "evolution with one thing changed: the physics step of the settings studies' "
        "reference (1\\,ms, same engine), the other engine at its default settings, a leg "
        "failed (each working leg in turn, locked and limp; the run's disabled leg stays "
        "disabled), or the ground friction (0.7 and 1.3 instead of 1.0). A run's value for a "
        "family is the median over the family's tests; each cell is the median over the "
        "strategy's runs of every condition and seed (the best of each row in bold)."
    )
    if compare:
        text += (
            f" $p_\\mathrm{{Holm}}$: two-sided Mann--Whitney U test of {COMPARED[0]} against "
            f"{COMPARED[1]} on those run values, Holm-corrected across the "
            f"{len(robustness_tests.FAMILIES)} families; $A_{{12}}$: Vargha--Delaney effect size, "
            "the "
            f"probability that a {COMPARED[0]} gait keeps more than a {COMPARED[1]} gait."
        )
    metas = [meta for _, meta in parts]
    if len(parts) == 1:
        (table, meta), provenance = parts[0], labels.provenance_sentence(metas)
        return f"{text} {provenance[:-1]}; {_runs_text(table, meta)}."
    text += f" {labels.provenance_sentence(metas)}"
    axes = labels.varying_axes(metas)
    for table, meta in parts:
        label = labels.setting_label(meta, axes)
        text += f" {label[0].upper()}{label[1:]}: {_runs_text(table, meta)}."
    return text


def _runs_text(table: pd.DataFrame, meta: dict) -> str:
    """How many runs of each strategy a setting's rows pool, and how many reproduced."""
    n = ", ".join(
        f"{s} {int(table[f'{s}_n'].max())}" for s in meta["strategies"] if f"{s}_n" in table
    )
    return (
        f"runs per strategy: {n}; {meta['runs_reproduced']} of {meta['runs_tested']} runs "
        "reproduced their fitness under their own settings bit for bit"
    )


def write_table(summaries: Sequence[Summary], out: Path) -> None:
    parts = [(results(rows, meta), meta) for rows, meta in summaries]
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    atomic.atomic_write_bytes(Path(out), to_latex(parts).encode())


# -- command line -------------------------------------------------------------------------
def _parser() -> argparse.ArgumentParser:
    """The command line: run folders to summarise, summaries to draw or tabulate, or both."""
    parser = argparse.ArgumentParser(
        prog="python -m hexapod_ga.report.tables.robustness_summary",
        description=__doc__.split("\n\n")[0],
    )
    parser.add_argument("runs", nargs="*", type=Path, help="run folders to summarise")
    parser.add_argument("--engine", choices=labels.ENGINES, help="the runs' engine")
    parser.add_argument("--fitness", default="paper", help="the runs' fitness (fitness.name)")
    parser.add_argument("--scale", help="the runs' scale")
    parser.add_argument(
        "--legs", type=int, default=SIX_LEGS, choices=LEG_COUNTS, help="the runs' robot.legs"
    )
    parser.add_argument("--damage", default="none", help="the runs' damage (1@600), or none")
    parser.add_argument("--summary-out", nargs=2, type=Path, metavar=("PARQUET", "META"))
    parser.add_argument(
        "--summary-in",
        nargs=2,
        type=Path,
        action="append",
        default=[],
        metavar=("PARQUET", "META"),
        help="a summary to draw or tabulate, once per setting (engine and fitness)",
    )
    parser.add_argument(
        "--figures", type=Path, help="folder to draw into ({engine}/{fitness}/robustness.*)"
    )
    parser.add_argument("--table", type=Path, help="robustness.tex to write")
    return parser


def main(argv: Sequence[str] | None = None) -> None:
    parser = _parser()
    args = parser.parse_args(argv)
    if args.runs:
        if not (args.summary_out and args.engine and args.scale):
            parser.error("run folders need --engine, --scale and --summary-out PARQUET META")
        try:
            summary = summarise(
                args.runs, args.scale, args.engine, args.fitness, args.legs, args.damage
            )
        except run_set.AggregationError as error:
            parser.exit(1, f"robustness summary: {error}\n")
        except atomic.UnreadableRunFile as error:  # a run folder's file: one line, exit 2
            refuse("hexapod_ga.report.tables.robustness_summary", error.as_usage())
        write_summary(summary, *args.summary_out)
        print(
            f"summarised the tests of {summary[1]['runs_tested']} runs into {args.summary_out[0]}"
        )
    if not (args.figures or args.table):
        if not args.runs:
            parser.error("nothing to do: give run folders, or --summary-in with --figures/--table")
        return
    if not args.summary_in:
        parser.error("--figures and --table need --summary-in PARQUET META")
    try:
        summaries = read_summaries(args.summary_in)
    except ValueError as error:
        parser.error(str(error))
    if args.table:
        write_table(summaries, args.table)
        print(f"wrote {args.table}")
    if args.figures:
        from hexapod_ga.report.figures.robustness_figure import (
            write_figures,  # it draws our numbers
        )

        written = write_figures(summaries, args.figures)
        print(f"wrote {len(written)} files to {args.figures}")


if __name__ == "__main__":
    main()
