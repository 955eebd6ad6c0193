"""What a sweep's runs cost: the CPU seconds of their simulations and their wall time, from each
run's own clocks, summed by setting and strategy.

Reads every finished run under FOLDER/data/runs (the working folder of a sweep or of a piece of
one) as the catalog of runs does (``hexapod-ga runs``, ``hexapod_ga.tracking``): the last row of
its ``generations.parquet`` holds ``cpu_time`` (CPU seconds of its simulations, in whichever
process ran them) and ``wall_time``, both summed over the run's sessions, so a run stopped and
resumed is counted once, whole; gaits reused from the memo cost nothing. These are the run's
own figures, not Snakemake's benchmark files (which time a job's last attempt only, and the
Python start-up beside it). Runs made before runs kept a CPU clock show ``--`` and are not in
the sums.

Prints a markdown table: for each setting (engine, fitness, scale, legs, damage) and strategy,
the runs, their evaluations and how many of them were simulated (the others reused a gait the
run had simulated before: the centralized GA's elites), the simulation CPU seconds, CPU s per
evaluation and per simulated gait, and the wall seconds; then the whole sweep. Give the
throughput figure of the same hour beside it (``python benchmarks/throughput.py``).

Run: ``python benchmarks/sweep_cost.py [FOLDER]`` (default: the current folder).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

RUNS = Path("data/runs")


def run_costs(folder: Path) -> pd.DataFrame:
    """One row per finished run under ``folder/data/runs``: its setting, strategy, evaluations
    and clocks (``cpu_time`` NaN where the run kept no CPU clock), as the catalog of runs reads
    them (``hexapod_ga.tracking``), and how many of its evaluations were simulated."""
    from hexapod_ga.runfolder import layout
    from hexapod_ga.tracking.catalog import State
    from hexapod_ga.tracking.listing import catalog

    rows = []
    for run in catalog(folder / RUNS):
        if run.state is not State.finished:
            continue
        reused = pd.read_parquet(Path(run.path) / layout.GENERATIONS, columns=["reused"])
        rows.append(
            {
                "engine": run.engine,
                "fitness": run.fitness,
                "scale": run.scale,
                "legs": run.legs,
                "damage": run.damage,
                "strategy": run.strategy,
                "seed": run.seed,
                "evaluations": run.evaluations,
                "simulated": run.evaluations - int(reused["reused"].sum()),
                "cpu_time": float("nan") if run.cpu_time is None else run.cpu_time,
                "wall_time": run.wall_time,
            }
        )
    return pd.DataFrame(rows)


def cost_table(costs: pd.DataFrame) -> str:
    """The markdown table of :func:`run_costs`' rows, by setting and strategy, then in all."""
    header = (
        "| engine | fitness | scale | legs | damage | strategy | runs | evaluations | simulated "
        "| simulation CPU s | CPU s per evaluation | CPU s per simulated gait | wall s |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    )
    keys = ["engine", "fitness", "scale", "legs", "damage", "strategy"]
    lines = [header]
    for key, group in costs.groupby(keys, sort=False):
        lines.append(_row([str(k) for k in key], group))
    lines.append(_row(["**all**", "", "", "", "", ""], costs))
    return "\n".join(lines)


def _row(cells: list[str], group: pd.DataFrame) -> str:
    timed = group.dropna(subset=["cpu_time"])
    if timed.empty:
        cpu = per_evaluation = per_simulation = "--"
    else:
        cpu = f"{timed['cpu_time'].sum():,.0f}"
        per_evaluation = f"{timed['cpu_time'].sum() / timed['evaluations'].sum():.3f}"
        per_simulation = f"{timed['cpu_time'].sum() / max(timed['simulated'].sum(), 1):.3f}"
    untimed = len(group) - len(timed)
    runs = f"{len(group)}" + (f" ({untimed} without a CPU clock)" if untimed else "")
    return (
        f"| {' | '.join(cells)} | {runs} | {int(group['evaluations'].sum()):,} "
        f"| {int(group['simulated'].sum()):,} | {cpu} | {per_evaluation} | {per_simulation} "
        f"| {group['wall_time'].sum():,.0f} |"
    )


def main(argv: list[str] | None = None) -> int:
    from common import benchmark_parser

    from hexapod_ga.config.usage import Check, UsageError

    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument(
        "folder",
        nargs="?",
        type=Check(f"a folder with {RUNS}/ in it", Path, lambda path: (path / RUNS).is_dir()),
        default=Path("."),
        metavar="FOLDER",
        help="the sweep's working folder",
    )
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    costs = run_costs(args.folder)
    if costs.empty:
        parser.refuse(
            UsageError("FOLDER", str(args.folder), f"a folder with finished runs in {RUNS}/")
        )
    print(cost_table(costs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
