"""A run's state between generations, and its checkpoint: what a killed run resumes from.

:class:`RunState` is everything the run loop keeps from one generation to the next: the
strategy's state, the evaluations done, the best gait so far, a row per effective generation
(``generations.parquet``'s, before its identity columns) and the run's clocks. The checkpoint
holds it as data (``hexapod_ga.runfolder.checkpoint``): the strategy's state and the best genome
as its tree, the rest as plain JSON, every value checked when it is read back.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import EFFECTIVE_GENERATION
from hexapod_ga.evaluate.gait_evaluator import Evaluation
from hexapod_ga.evolve.memo import BatchResult
from hexapod_ga.evolve.strategies import Batch
from hexapod_ga.runfolder import atomic
from hexapod_ga.runfolder.checkpoint import Allowed, read_checkpoint, write_checkpoint
from hexapod_ga.sim.simulator import Ending


@dataclass
class RunState:
    """Everything a checkpoint holds: the strategy's state and the best genome as the
    checkpoint's tree, the rest as plain JSON (``hexapod_ga.runfolder.checkpoint``)."""

    strategy: dict[str, Any]
    evaluations: int = 0
    generation_rows: list[dict[str, Any]] = field(default_factory=list)
    best_fitness: float = -math.inf
    best_genome: np.ndarray | None = None
    best_evaluation: int = -1
    best_generation: int = -1
    wall_time: float = 0.0  # seconds the run has spent up to its last checkpoint, all sessions
    cpu_time: float = 0.0  # CPU seconds of its simulations up to then, in whichever process
    # once the run's leg has failed (cfg.damage): where, the best gait before it, and that gait
    # scored again with the leg failed, from which the best so far restarts (fail_leg)
    damage: dict[str, Any] | None = None


# RunState's fields that are not plain JSON: the checkpoint's tree
_TREE_FIELDS = ("strategy", "best_genome")


def write_state(
    path: Path, resolved_config: dict[str, Any], state: RunState, allowed: Allowed
) -> None:
    """The run's checkpoint, as data."""
    fields = dataclasses.fields(RunState)
    run = {f.name: getattr(state, f.name) for f in fields if f.name not in _TREE_FIELDS}
    tree = {key: getattr(state, key) for key in _TREE_FIELDS}
    write_checkpoint(path, resolved_config, run, tree, allowed)


def read_state(path: Path, allowed: Allowed) -> RunState:
    """The RunState of a checkpoint; ``UnreadableRunFile`` if it is not one."""
    saved = read_checkpoint(path, allowed)
    tree = saved.tree
    names = {f.name for f in dataclasses.fields(RunState)}
    if not isinstance(tree, dict) or set(tree) != set(_TREE_FIELDS):
        raise atomic.UnreadableRunFile(path, "its tree is not a run's state")
    if set(saved.run) | set(_TREE_FIELDS) != names:
        raise atomic.UnreadableRunFile(path, "its run's counters are not those of this version")
    problem = _run_problem(saved.run, tree["best_genome"])
    if problem:
        raise atomic.UnreadableRunFile(path, problem)
    return RunState(**saved.run, **tree)


def _number(value: Any, kind: type) -> bool:
    if isinstance(value, bool) or not isinstance(value, int | float if kind is float else int):
        return False
    return not (isinstance(value, float) and math.isnan(value))


_RUN_NUMBERS = {
    "evaluations": int,
    "best_fitness": float,
    "best_evaluation": int,
    "best_generation": int,
    "wall_time": float,
    "cpu_time": float,
}
_ROW_KEYS = frozenset(
    [
        "effective_generation",
        "evaluations",
        "generation",
        "fitness_mean",
        "fitness_max",
        "fitness_min",
        "fitness_std",
        "best_so_far",
        "wall_time",
        "cpu_time",
        "fell",
        "unstable",
        "reused",
    ]
)


def _run_problem(run: dict[str, Any], best_genome: Any) -> str | None:
    """What is wrong with a checkpoint's counters, rows and best genome, or None."""
    for key, kind in _RUN_NUMBERS.items():
        if not _number(run[key], kind):
            return f"its {key} is {run[key]!r}, not a {kind.__name__}"
    rows = run["generation_rows"]
    if not isinstance(rows, list) or not all(
        isinstance(row, dict)
        and row.keys() == _ROW_KEYS
        and all(_number(value, float) for value in row.values())
        for row in rows
    ):
        return "its generation rows are not those a run writes"
    if run["damage"] is not None and _damage_problem(run["damage"]):
        return f"its damage record is not one a run writes ({_damage_problem(run['damage'])})"
    if best_genome is not None and not (
        isinstance(best_genome, np.ndarray)
        and best_genome.dtype == np.float64
        and best_genome.shape[1:] == robot.CHROMOSOME_SHAPE
    ):
        return "its best genome is not a genome"
    return None


def record_batch(state: RunState, batch: Batch, result: BatchResult) -> None:
    """The state after a batch: its best gait if better, a row per effective generation, the
    evaluations counted. The best so far of the rows is the state's best before the batch."""
    first = state.evaluations
    fitness = result.fitness
    running_best = state.best_fitness
    best = int(np.argmax(fitness))
    if fitness[best] > state.best_fitness:
        state.best_fitness = float(fitness[best])
        state.best_genome = np.array(batch.genomes[best])
        state.best_evaluation = first + best
        state.best_generation = batch.generation
    fell = np.isin(result.ending, [e.code for e in Ending if e.fell])
    unstable = result.ending == Ending.unstable.code
    for start in range(0, len(fitness), EFFECTIVE_GENERATION):
        part = slice(start, start + EFFECTIVE_GENERATION)
        chunk = fitness[part]
        running_best = max(running_best, float(chunk.max()))
        done = first + start + len(chunk)
        state.generation_rows.append(
            {
                "effective_generation": (first + start) // EFFECTIVE_GENERATION,
                "evaluations": done,
                "generation": batch.generation,
                "fitness_mean": float(chunk.mean()),
                "fitness_max": float(chunk.max()),
                "fitness_min": float(chunk.min()),
                "fitness_std": float(chunk.std(ddof=0)),
                "best_so_far": running_best,
                "wall_time": state.wall_time,
                "cpu_time": state.cpu_time,
                "fell": int(fell[part].sum()),
                "unstable": int(unstable[part].sum()),
                "reused": int(result.reused[part].sum()),
            }
        )
    state.evaluations = first + len(fitness)


def fail_leg(state: RunState, leg: int, mode: str, rescored: Evaluation) -> None:
    """The state at the moment the run's leg fails: the best gait so far kept as the best before
    the damage, its fitness with the leg failed (``rescored``, one simulation apart from the
    budget) the best so far from which the run goes on."""
    state.damage = {
        "at": state.evaluations,
        "leg": int(leg),
        "mode": str(mode),
        "before": {
            "fitness": state.best_fitness,
            "genome": np.asarray(state.best_genome).tolist(),
            "evaluation": state.best_evaluation,
            "generation": state.best_generation,
        },
        "rescored": {
            "fitness": float(rescored.fitness),
            "ending": rescored.ending.value,
            "end_step": int(rescored.end_step),
        },
    }
    state.best_fitness = float(rescored.fitness)


def _damage_problem(damage: Any) -> str | None:
    """What is wrong with a checkpoint's damage record, or None."""
    if not isinstance(damage, dict) or set(damage) != {"at", "leg", "mode", "before", "rescored"}:
        return "its keys"
    before, rescored = damage["before"], damage["rescored"]
    if not (_number(damage["at"], int) and _number(damage["leg"], int)):
        return "where and which leg"
    if not isinstance(before, dict) or not _number(before.get("fitness"), float):
        return "the best gait before the damage"
    genome = np.asarray(before.get("genome"), dtype=object)
    if genome.ndim != 3 or genome.shape[1:] != robot.CHROMOSOME_SHAPE:
        return "the genome before the damage"
    if not isinstance(rescored, dict) or not _number(rescored.get("fitness"), float):
        return "the fitness with the leg failed"
    return None
