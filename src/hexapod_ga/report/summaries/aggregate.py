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
from hexapod_ga.config.choices import LEG_COUNTS
from hexapod_ga.config.settings import EFFECTIVE_GENERATION, SIX_LEGS, Engine, FitnessName
from hexapod_ga.config.usage import refuse
from hexapod_ga.report import labels
from hexapod_ga.report.summaries import run_order, shared_config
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
GENERATIONS, EVALUATIONS = runfolder.GENERATIONS, runfolder.EVALUATIONS
# The settings all runs of one scale must share for their numbers to be comparable.
SHARED_SETTINGS = {
    "engine": ("sim", "engine"),
    "fitness": ("fitness", "name"),
    "scale": ("scale",),
    "budget": ("budget",),
    "window": ("sim", "window"),
    "physics_step": ("sim", "physics_step"),
    "control_step": ("sim", "control_step"),
}
MUJOCO_STEP = ("sim", "mujoco", "timestep")  # a MuJoCo run's physics step
# A manifest from before runs named their engine is PyBullet's, from before the fitness group the
# paper's fitness: the only ones then (the replay, rebuilding the config, takes the same).
MANIFEST_DEFAULTS = {
    ("sim", "engine"): Engine.pybullet.value,
    ("fitness", "name"): FitnessName.paper.value,
    # a six-legged run's manifest names no robot (hexapod_ga.evolve.compose.to_run_config)
    ("robot", "legs"): SIX_LEGS,
}
LEGS = ("robot", "legs")


class AggregationError(RuntimeError):
    """The run folders cannot be summarised together; the message says which and why."""


@dataclass(frozen=True)
class RunFolder:
    """What is known of a run before its logs are read."""

    path: Path
    manifest: dict[str, Any]
    evaluations: int  # rows of evaluations.parquet, read from the file's footer

    @property
    def config(self) -> dict[str, Any]:
        return self.manifest.get("config", {})

    def setting(self, keys: tuple[str, ...]) -> Any:
        """A value of the run's resolved config (``("robot", "legs")``), or its default where a
        manifest written before the key existed names none (:data:`MANIFEST_DEFAULTS`)."""
        return _lookup(self, keys)

    @property
    def key(self) -> tuple[str, str, str, str, int]:
        """(engine, fitness, strategy, ablate, seed), from the manifest's resolved config."""
        return (
            str(_lookup(self, ("sim", "engine"))),
            str(_lookup(self, ("fitness", "name"))),
            str(_lookup(self, ("strategy", "name"))),
            str(_lookup(self, ("ablate",))),
            int(_lookup(self, ("seed",))),
        )


@dataclass(frozen=True)
class Summary:
    curves: pd.DataFrame
    finals: pd.DataFrame
    meta: dict[str, Any]


def open_run(path: Path) -> RunFolder:
    """Read a run's manifest and its number of evaluations (from the parquet footer only)."""
    path = Path(path)
    manifest_path = path / runfolder.MANIFEST
    if not manifest_path.exists():
        raise AggregationError(f"{path}: no {runfolder.MANIFEST}; is this a run folder?")
    manifest = runfolder.read_manifest(path, schemas.RESULTS_MANIFEST)
    evaluations_path = path / runfolder.EVALUATIONS
    n = runfolder.parquet_rows(evaluations_path) if evaluations_path.exists() else 0
    return RunFolder(path=path, manifest=manifest, evaluations=n)


def check_runs(
    runs: Sequence[RunFolder],
    scale: str,
    engine: str = Engine.pybullet.value,
    fitness: str = FitnessName.paper.value,
    legs: int = SIX_LEGS,
) -> dict[str, Any]:
    """Refuse runs that are unfinished, duplicated, or disagree on a shared setting; return the
    settings they share (:data:`SHARED_SETTINGS`), and ``legs`` for a robot other than the
    six-legged Mantis (a summary without it is six-legged)."""
    if not runs:
        raise AggregationError(
            f"no run folders given for engine {engine!r}, fitness {fitness!r}, scale {scale!r}"
        )
    unfinished = [
        f"{run.path} (status {run.manifest.get('status')!r})"
        for run in runs
        if run.manifest.get("status") != "complete"
    ]
    if unfinished:
        raise AggregationError(
            f"{len(unfinished)} run(s) are not complete; finish them (rerun the workflow, which "
            "resumes them) before aggregating:\n  " + "\n  ".join(unfinished)
        )
    seen: dict[tuple[str, str, str, str, int], Path] = {}
    for run in runs:
        if run.key in seen:
            raise AggregationError(f"{run.path} and {seen[run.key]} are the same run {run.key}")
        seen[run.key] = run.path

    shared = {name: _shared_value(runs, name, keys) for name, keys in SHARED_SETTINGS.items()}
    if shared["engine"] == Engine.mujoco:  # MuJoCo's own step, not PyBullet's sim.physics_step
        shared["physics_step"] = _shared_value(runs, "physics_step", MUJOCO_STEP)
    shared["legs"] = int(_shared_value(runs, "legs", LEGS))
    for name, asked in (("engine", engine), ("fitness", fitness), ("scale", scale), ("legs", legs)):
        if shared[name] != asked:
            raise AggregationError(
                f"the runs are of {name} {shared[name]!r}, not {asked!r} as asked "
                f"(e.g. {runs[0].path})"
            )
    if shared["legs"] == SIX_LEGS:
        del shared["legs"]
    return shared


def shared_settings(meta: dict[str, Any]) -> dict[str, Any]:
    """What :func:`check_runs` returned for a summary's runs, read back from its ``meta``."""
    legs = {"legs": meta["legs"]} if "legs" in meta else {}
    return {key: meta[key] for key in SHARED_SETTINGS} | legs


def summarise_run(
    key: tuple[str, str, str, str, int],
    generations: pd.DataFrame,
    evaluations: pd.DataFrame,
    common_evaluations: int,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """One run's curve and final numbers from its logs.

    Args:
        key: (engine, fitness, strategy, ablate, seed).
        generations: ``generations.parquet`` with at least :data:`CURVE_COLUMNS`.
        evaluations: ``evaluations.parquet`` with at least ``evaluation`` and ``fitness``.
        common_evaluations: the evaluation count every run of the scale reached.

    Returns:
        The curve (``KEYS`` + :data:`CURVE_COLUMNS`, one row per effective generation) and the
        run's row of ``finals`` (without its path).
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
        "best_fitness_common": float(fitness[:common_evaluations].max()),
        "best_fitness": float(fitness.max()),
        "evaluations": n,
        "generations": n // EFFECTIVE_GENERATION,
    }
    return curve.reset_index(drop=True), final


def aggregate(
    run_dirs: Sequence[Path],
    scale: str,
    engine: str = Engine.pybullet.value,
    fitness: str = FitnessName.paper.value,
    legs: int = SIX_LEGS,
) -> Summary:
    """Read every run folder once and summarise them (see the module's docstring)."""
    runs = [open_run(Path(p)) for p in run_dirs]
    shared = check_runs(runs, scale, engine, fitness, legs)
    common = min(run.evaluations for run in runs)
    if common == 0:
        empty = [str(run.path) for run in runs if run.evaluations == 0]
        raise AggregationError(f"runs without evaluations: {', '.join(empty)}")

    curves, finals = [], []
    for run in runs:
        generations = tables.read_table(run.path / GENERATIONS, schemas.GENERATIONS, CURVE_COLUMNS)
        evaluations = tables.read_table(run.path / EVALUATIONS, schemas.EVALUATIONS, FINAL_COLUMNS)
        curve, final = summarise_run(run.key, generations, evaluations, common)
        best = contents.read_json(run.path / runfolder.BEST, schemas.BEST)
        if not math.isclose(float(best["fitness"]), final["best_fitness"], rel_tol=1e-9):
            raise AggregationError(
                f"{run.path}: best.json says {best['fitness']} but the best evaluation scored "
                f"{final['best_fitness']}"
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
    finals_frame = finals_frame.astype({"seed": "int64", "evaluations": "int64"})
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


def _shared_value(runs: list[RunFolder], name: str, keys: tuple[str, ...]) -> Any:
    """The one value of a setting that all runs share; AggregationError if they disagree."""
    values: dict[Any, list[Path]] = {}
    for run in runs:
        values.setdefault(_lookup(run, keys), []).append(run.path)
    if len(values) > 1:
        listing = "\n  ".join(
            f"{name} = {value!r}: {len(paths)} run(s), e.g. {paths[0]}"
            for value, paths in values.items()
        )
        raise AggregationError(f"the runs disagree on {name}:\n  {listing}")
    return next(iter(values))


def _lookup(run: RunFolder, keys: tuple[str, ...]) -> Any:
    value: Any = run.config
    for k in keys:
        if not isinstance(value, dict) or k not in value:
            if keys in MANIFEST_DEFAULTS:
                return MANIFEST_DEFAULTS[keys]
            raise AggregationError(f"{run.path}: manifest config has no {'.'.join(keys)}")
        value = value[k]
    return value


def run_record(run: RunFolder) -> dict[str, Any]:
    git = run.manifest.get("git") or {}
    engine, fitness, strategy, ablate, seed = run.key
    return {
        "engine": engine,
        "fitness": fitness,
        "strategy": strategy,
        "ablate": ablate,
        "seed": seed,
        "run": str(run.path),
        "status": run.manifest.get("status"),
        "evaluations": run.evaluations,
        "git_commit": git.get("commit"),
        "git_dirty": git.get("dirty"),
        "environment_lock_sha256": run.manifest.get("environment_lock_sha256"),
        "code_sha256": run.manifest.get("code_sha256"),
        "started": run.manifest.get("started"),
        "finished": run.manifest.get("finished"),
    }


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
    parser.add_argument("--curves", required=True, type=Path, help="curves.parquet to write")
    parser.add_argument("--finals", required=True, type=Path, help="finals.parquet to write")
    parser.add_argument("--meta", required=True, type=Path, help="meta.json to write")
    parser.add_argument("runs", nargs="+", type=Path, help="run folders")
    args = parser.parse_args(argv)
    try:
        summary = aggregate(args.runs, args.scale, args.engine, args.fitness, args.legs)
    except AggregationError as error:
        parser.exit(1, f"aggregate: {error}\n")
    except runfolder.DamagedRunFile as error:  # a run folder's file: one line, exit 2
        refuse(PROGRAM, error.as_usage())
    write_summary(summary, args.curves, args.finals, args.meta)
    common = summary.meta["common_evaluations"]
    print(
        f"aggregated {len(summary.finals)} runs of engine {args.engine}, fitness {args.fitness}, "
        f"scale {args.scale}: common evaluation count {common}"
    )


if __name__ == "__main__":
    main()
