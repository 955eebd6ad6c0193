"""Aggregation: every run folder of one engine, fitness and scale, read once, into
``data/summary/{engine}/{fitness}/{scale}/``.

It writes ``curves.parquet`` (a row per run and effective generation: evaluations so far, mean
and maximum fitness, best so far), ``finals.parquet`` (a row per run: its best fitness at the
common evaluation count and its own) and ``meta.json`` (the shared settings and every run);
every column: ``docs/pipeline.md``, "The summary".

The common evaluation count is the largest number of evaluations that every run reached:
strategies spend their budget in whole generations of different sizes (50, 300, or 250 with a
leg disabled), so their runs can end at different counts, and final values are compared there.

Only the columns needed are read from ``evaluations.parquet`` (150,000 rows per run at paper
scale). Runs that are not complete, or that disagree on a shared setting (engine, fitness, scale,
budget, window, steps, legs), are refused: each setting is summarised apart.

Command line (what the Snakemake rule ``aggregate`` calls)::

    python -m hexapod_ga.report.summaries.aggregate --engine pybullet --fitness paper \\
        --scale demo --curves data/summary/pybullet/paper/demo/curves.parquet \\
        --finals data/summary/pybullet/paper/demo/finals.parquet \\
        --meta data/summary/pybullet/paper/demo/meta.json RUN_DIR...
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hexapod_ga import runfolder
from hexapod_ga.config import damage as damages
from hexapod_ga.config.choices import LEG_COUNTS
from hexapod_ga.config.settings import EFFECTIVE_GENERATION, SIX_LEGS, Engine, FitnessName
from hexapod_ga.config.usage import refuse
from hexapod_ga.report import labels
from hexapod_ga.report.summaries import run_order, shared_config
from hexapod_ga.report.summaries.run_set import (
    AggregationError,
    RunFolder,
    check_runs,
    open_run,
    run_record,
)
from hexapod_ga.runfolder import contents, schemas, tables

KEYS = run_order.KEYS
PROGRAM = "hexapod_ga.report.summaries.aggregate"
CURVE_COLUMNS = [
    "effective_generation",
    "evaluations",
    "fitness_mean",
    "fitness_max",
    "best_so_far",
]
FINAL_COLUMNS = ["evaluation", "fitness"]
# finals.parquet's columns of a damaged run (docs/damage.md): the evaluation the leg failed at,
# the best fitness before it, that gait scored with the leg failed, the strategy's generation
DAMAGE_COLUMNS = ["damage_at", "before_damage", "at_damage", "generation_size"]
DAMAGE_INTEGERS = ("damage_at", "generation_size")
GENERATIONS, EVALUATIONS = runfolder.GENERATIONS, runfolder.EVALUATIONS


@dataclass(frozen=True)
class Summary:
    curves: pd.DataFrame
    finals: pd.DataFrame
    meta: dict[str, Any]


def summarise_run(
    key: tuple[str, str, str, str, int],
    generations: pd.DataFrame,
    evaluations: pd.DataFrame,
    common_evaluations: int,
    damage: dict[str, Any] | None = None,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """One run's curve and final numbers from its logs.

    Args:
        key: (engine, fitness, strategy, ablate, seed).
        generations: ``generations.parquet`` with at least :data:`CURVE_COLUMNS` (and
            ``generation`` for a damaged run).
        evaluations: ``evaluations.parquet`` with at least ``evaluation`` and ``fitness``.
        common_evaluations: the evaluation count every run of the scale reached.
        damage: a damaged run's ``best.json`` entry ``damage`` (None: no damage). From its
            ``at`` on the best so far restarts from the rescored fitness, so the run's best and
            its best at the common count are those of the gaits since, or the rescored one.

    Returns:
        The curve (``KEYS`` + :data:`CURVE_COLUMNS`, one row per effective generation) and the
        run's row of ``finals`` (without its path; with :data:`DAMAGE_COLUMNS` if damaged).
    """
    evaluation = evaluations["evaluation"].to_numpy()
    order = np.argsort(evaluation, kind="stable")
    evaluation = evaluation[order]
    fitness = evaluations["fitness"].to_numpy(dtype=float)[order]
    n = evaluation.size
    if not np.array_equal(evaluation, np.arange(n)):
        raise AggregationError(f"run {key}: evaluations are not numbered 0..{n - 1} once each")
    if n < common_evaluations:
        raise AggregationError(f"run {key}: {n} evaluations, fewer than {common_evaluations}")
    curve = generations[CURVE_COLUMNS].sort_values("effective_generation", kind="stable")
    if len(curve) and int(curve["evaluations"].iloc[-1]) != n:
        raise AggregationError(
            f"run {key}: generations.parquet ends at {int(curve['evaluations'].iloc[-1])} "
            f"evaluations but evaluations.parquet holds {n}"
        )
    curve = curve.astype({"effective_generation": "int64", "evaluations": "int64"})
    for i, (name, value) in enumerate(zip(KEYS, key, strict=True)):
        curve.insert(i, name, np.int64(value) if name == "seed" else value)
    final = {
        **dict(zip(KEYS, key, strict=True)),
        "best_fitness_common": best_up_to(fitness, common_evaluations, damage),
        "best_fitness": best_up_to(fitness, n, damage),
        "evaluations": n,
        "generations": n // EFFECTIVE_GENERATION,
    }
    if damage is not None:
        final |= damage_numbers(key, generations, damage)
    return curve.reset_index(drop=True), final


def best_up_to(fitness: np.ndarray, count: int, damage: dict[str, Any] | None) -> float:
    """The best so far after ``count`` evaluations: the best of them; in a damaged run past its
    damage, the best of those since it and the rescored fitness."""
    if damage is None or count <= int(damage["at"]):
        return float(fitness[:count].max())
    since = fitness[int(damage["at"]) : count]
    return float(max(float(damage["rescored"]["fitness"]), since.max(initial=-np.inf)))


def damage_numbers(key: tuple, generations: pd.DataFrame, damage: dict[str, Any]) -> dict:
    """A damaged run's :data:`DAMAGE_COLUMNS`: the generation size is the evaluations of its
    strategy's first generation (``generations.parquet``'s rows of generation 0)."""
    first = generations.loc[generations["generation"] == 0, "evaluations"]
    if not len(first):
        raise AggregationError(f"run {key}: generations.parquet has no row of generation 0")
    return {
        "damage_at": int(damage["at"]),
        "before_damage": float(damage["before"]["fitness"]),
        "at_damage": float(damage["rescored"]["fitness"]),
        "generation_size": int(first.max()),
    }


def aggregate(
    run_dirs: Sequence[Path],
    scale: str,
    engine: str = Engine.pybullet.value,
    fitness: str = FitnessName.paper.value,
    legs: int = SIX_LEGS,
    damage: str = damages.NONE,
) -> Summary:
    """Read every run folder once and summarise them (see the module's docstring)."""
    runs = [open_run(Path(p)) for p in run_dirs]
    shared = check_runs(runs, scale, engine, fitness, legs, damage)
    common = min(run.evaluations for run in runs)
    if common == 0:
        empty = [str(run.path) for run in runs if run.evaluations == 0]
        raise AggregationError(f"runs without evaluations: {', '.join(empty)}")

    curves, finals = [], []
    for run in runs:
        damaged = run.damage is not None
        generations = tables.read_table(
            run.path / GENERATIONS,
            schemas.GENERATIONS,
            CURVE_COLUMNS + (["generation"] if damaged else []),
        )
        evaluations = tables.read_table(run.path / EVALUATIONS, schemas.EVALUATIONS, FINAL_COLUMNS)
        best_schema = schemas.DAMAGED_BEST if damaged else schemas.BEST
        best = contents.read_json(run.path / runfolder.BEST, best_schema)
        at_damage = best["damage"] if damaged else None
        curve, final = summarise_run(run.key, generations, evaluations, common, at_damage)
        if not math.isclose(float(best["fitness"]), final["best_fitness"], rel_tol=1e-9):
            raise AggregationError(
                f"{run.path}: best.json says {best['fitness']} but the best evaluation "
                f"{'since the damage ' if damaged else ''}scored {final['best_fitness']}"
            )
        final["run"] = str(run.path)
        curves.append(curve)
        finals.append(final)

    return summary_of(
        pd.concat(curves, ignore_index=True),
        pd.DataFrame(finals),
        shared,
        settings=_config(shared_config.shared_config, runs),
        strategy_settings=_config(shared_config.strategy_configs, runs),
        runs=[run_record(run) for run in runs],
    )


def summary_of(
    curves: pd.DataFrame,
    finals: pd.DataFrame,
    shared: dict[str, Any],
    settings: dict[str, Any],
    strategy_settings: dict[str, Any],
    runs: Sequence[dict[str, Any]],
) -> Summary:
    """The summary of runs, however they were read (from run folders, :func:`aggregate`, or from
    pieces' summaries, ``hexapod_ga.report.pieces``): their curves and finals in canonical order,
    and the meta.

    Args:
        curves: the runs' rows of ``curves.parquet``, in any order.
        finals: the runs' rows of ``finals.parquet``, in any order.
        shared: the settings the runs share (:func:`check_runs`).
        settings: the config the runs share (:func:`shared_config`).
        strategy_settings: each strategy's settings (:func:`strategy_configs`).
        runs: every run's record (:func:`run_record`), in any order.
    """
    curves_frame = run_order.canonical_order(curves, ["effective_generation"])
    finals_frame = run_order.canonical_order(finals, [])
    integers = ["seed", "evaluations", *(c for c in DAMAGE_INTEGERS if c in finals_frame)]
    finals_frame = finals_frame.astype(dict.fromkeys(integers, "int64"))
    common = min(int(run["evaluations"]) for run in runs)
    strategies = labels.ordered(finals_frame["strategy"], labels.STRATEGIES)
    meta = {
        **shared,
        "effective_generation": EFFECTIVE_GENERATION,
        "common_evaluations": common,
        "common_generations": common // EFFECTIVE_GENERATION,
        "strategies": strategies,
        "conditions": labels.ordered(finals_frame["ablate"], labels.CONDITIONS),
        "seeds": sorted(int(s) for s in finals_frame["seed"].unique()),
        "settings": settings,
        "strategy_settings": {name: strategy_settings[name] for name in strategies},
        "runs": run_order.sorted_records(runs),
    }
    return Summary(curves=curves_frame, finals=finals_frame, meta=meta)


def _config(read, runs: Sequence[RunFolder]) -> dict[str, Any]:
    """What ``read`` (of :mod:`shared_config`) finds the runs share; AggregationError if not."""
    try:
        return read(runs)
    except shared_config.ConfigMismatch as error:
        raise AggregationError(str(error)) from error


def write_summary(summary: Summary, curves: Path, finals: Path, meta: Path) -> None:
    """Write the three summary files, each atomically."""
    for path in (curves, finals, meta):
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    runfolder.atomic_write_parquet(Path(curves), summary.curves)
    runfolder.atomic_write_parquet(Path(finals), summary.finals)
    runfolder.atomic_write_json(Path(meta), summary.meta)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m hexapod_ga.report.summaries.aggregate", description=__doc__.split("\n\n")[0]
    )
    for name, choices in (("engine", labels.ENGINES), ("fitness", labels.FITNESSES)):
        parser.add_argument(f"--{name}", required=True, choices=choices, help=f"the runs' {name}")
    parser.add_argument("--scale", required=True, help="smoke, demo, study or paper")
    parser.add_argument(
        "--legs", type=int, default=SIX_LEGS, choices=LEG_COUNTS, help="the runs' robot.legs"
    )
    parser.add_argument(
        "--damage",
        default=damages.NONE,
        help="the leg the runs lose mid-run, as the sweep writes it (1@600), or none",
    )
    parser.add_argument("--curves", required=True, type=Path, help="curves.parquet to write")
    parser.add_argument("--finals", required=True, type=Path, help="finals.parquet to write")
    parser.add_argument("--meta", required=True, type=Path, help="meta.json to write")
    parser.add_argument("runs", nargs="+", type=Path, help="run folders")
    args = parser.parse_args(argv)
    try:
        summary = aggregate(
            args.runs, args.scale, args.engine, args.fitness, args.legs, args.damage
        )
    except AggregationError as error:
        parser.exit(1, f"aggregate: {error}\n")
    except runfolder.UnreadableRunFile as error:  # a run folder's file: one line, exit 2
        refuse(PROGRAM, error.as_usage())
    write_summary(summary, args.curves, args.finals, args.meta)
    common = summary.meta["common_evaluations"]
    print(
        f"aggregated {len(summary.finals)} runs of engine {args.engine}, fitness {args.fitness}, "
        f"scale {args.scale}: common evaluation count {common}"
    )


if __name__ == "__main__":
    main()
