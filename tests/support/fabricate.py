"""Synthetic run folders for the report's, the recording's and the workflow's tests; no simulation.

A test helper, kept under ``tests/`` so that it does not ship in the package.

:func:`fabricate_run` writes a complete run folder that follows the engine's contract (the
columns of ``evaluations.parquet`` and ``generations.parquet``, ``best.json``, ``manifest.json``)
from seeded random numbers that depend only on (engine, fitness, strategy, ablate, seed, budget).
"""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from hexapod_ga.config import choices, robot
from hexapod_ga.config.settings import (
    EFFECTIVE_GENERATION,
    Engine,
    FitnessName,
    MujocoConfig,
    SimConfig,
)
from hexapod_ga.evolve.compose import register_configs
from hexapod_ga.report import labels
from hexapod_ga.runfolder import atomic, layout
from support.workflow import SWEEP_STRATEGIES

_LEVEL = {"decentralized": 12.0, "coev": 9.0, "centralized": 7.0}  # metres, made up
_ENGINE_LEVEL = {"pybullet": 1.0, "mujoco": 0.8}  # made up, so that the engines' numbers differ
_FITNESS_LEVEL = {"paper": 1.0, "walking": 0.6}  # made up, likewise for the fitnesses


def scale_settings(scale: str, engine: str = Engine.pybullet.value) -> dict[str, float]:
    """Budget, window and physics step of a Hydra scale (``conf/scale/{scale}.yaml``) under an
    engine (a scale may choose them by engine, with ``${by_engine:...}``)."""
    register_configs()  # the resolvers conf/ uses
    settings = OmegaConf.merge(
        {"sim": {"engine": engine}, "robot": {"legs": robot.SIX_LEGS}},
        OmegaConf.load(robot.REPO_ROOT / "conf" / "scale" / f"{scale}.yaml"),
    )
    sim = settings.get("sim", {})
    return {
        "budget": int(settings.budget),
        "window": float(sim.get("window", SimConfig.window)),
        "physics_step": float(sim.get("physics_step", SimConfig.physics_step)),
    }


def generation_size(strategy: str, ablate: str) -> int:
    """Evaluations per generation of a strategy (the engine's rule)."""
    if strategy == "coev":
        legs = robot.mantis().legs - (ablate != "none")
        return legs * EFFECTIVE_GENERATION
    return EFFECTIVE_GENERATION


def evaluations_in_budget(strategy: str, ablate: str, budget: int) -> int:
    """A budget is spent in whole generations, up to the budget."""
    size = generation_size(strategy, ablate)
    return (budget // size) * size


def _rng(engine: str, strategy: str, ablate: str, seed: int, fitness: str) -> np.random.Generator:
    return np.random.default_rng(
        [
            seed,
            SWEEP_STRATEGIES.index(strategy),
            choices.conditions(6).index(ablate),
            labels.ENGINES.index(engine),
            labels.FITNESSES.index(fitness),
        ]
    )


def synthetic_logs(
    strategy: str,
    ablate: str,
    seed: int,
    budget: int,
    engine: str = Engine.pybullet.value,
    fitness: str = FitnessName.paper.value,
) -> tuple[pd.DataFrame, pd.DataFrame, dict[str, Any]]:
    """``evaluations.parquet``, ``generations.parquet`` and ``best.json`` of a made-up run."""
    n = evaluations_in_budget(strategy, ablate, budget)
    size = generation_size(strategy, ablate)
    rng = _rng(engine, strategy, ablate, seed, fitness)
    evaluation = np.arange(n, dtype=np.int64)
    level = _LEVEL[strategy] * _ENGINE_LEVEL[engine] * _FITNESS_LEVEL[fitness]
    level *= 1.0 if ablate == "none" else 0.7
    level *= rng.uniform(0.8, 1.2)
    progress = 1.0 - np.exp(-(evaluation + 1) / max(budget / 4, 1))
    fitness = np.maximum(0.0, level * progress * rng.uniform(0.2, 1.0, n) + rng.normal(0.0, 0.2, n))
    if strategy == "coev":
        legs = [leg for leg in range(robot.mantis().legs) if str(leg) != ablate]
        scored_leg = np.asarray(legs, dtype=np.int64)[(evaluation % size) // EFFECTIVE_GENERATION]
    else:
        scored_leg = np.full(n, -1, dtype=np.int64)
    genomes = rng.uniform(-1.0, 1.0, (n, robot.mantis().genome_size))
    columns: dict[str, Any] = {
        "evaluation": evaluation,
        "generation": evaluation // size,
        "effective_generation": evaluation // EFFECTIVE_GENERATION,
        "fitness": fitness,
        "scored_leg": scored_leg,
    }
    columns.update(dict(zip(robot.mantis().genome_column_names(), genomes.T, strict=True)))
    evaluations = pd.DataFrame(columns)
    evaluations["strategy"] = strategy
    evaluations["ablate"] = ablate
    evaluations["seed"] = np.int64(seed)

    blocks = fitness.reshape(-1, EFFECTIVE_GENERATION)
    effective = np.arange(blocks.shape[0], dtype=np.int64)
    generations = pd.DataFrame(
        {
            "effective_generation": effective,
            "evaluations": (effective + 1) * EFFECTIVE_GENERATION,
            "generation": ((effective + 1) * EFFECTIVE_GENERATION - 1) // size,
            "fitness_mean": blocks.mean(axis=1),
            "fitness_max": blocks.max(axis=1),
            "fitness_min": blocks.min(axis=1),
            "fitness_std": blocks.std(axis=1),
            "best_so_far": np.maximum.accumulate(blocks.max(axis=1)),
            "wall_time": 0.1 * (effective + 1),
        }
    )
    generations["strategy"] = strategy
    generations["ablate"] = ablate
    generations["seed"] = np.int64(seed)
    best_index = int(np.argmax(fitness))
    best = {
        "fitness": float(fitness[best_index]),
        "genome": genomes[best_index].reshape(robot.mantis().genome_shape).tolist(),
        "evaluation": best_index,
        "generation": int(best_index // size),
        "effective_generation": int(best_index // EFFECTIVE_GENERATION),
    }
    return evaluations, generations, best


def manifest(
    strategy: str,
    ablate: str,
    seed: int,
    scale: str,
    budget: int,
    window: float,
    status: str = "complete",
    physics_step: float = SimConfig.physics_step,
    engine: str = Engine.pybullet.value,
    fitness: str = FitnessName.paper.value,
) -> dict[str, Any]:
    """A manifest with the fields the report reads."""
    stamp = dt.datetime.now(dt.UTC).isoformat(timespec="microseconds")
    return {
        "status": status,
        "config": {
            "strategy": {"name": strategy},
            "scale": scale,
            "budget": int(budget),
            "ablate": ablate,
            "seed": int(seed),
            "fitness": {"name": fitness},
            "sim": {
                "engine": engine,
                "window": float(window),
                "physics_step": physics_step,
                "control_step": 0.032,
                "mujoco": {"timestep": MujocoConfig.timestep},
            },
        },
        "git": {"commit": "0" * 40, "dirty": False},
        "environment_lock_sha256": None,
        "started": stamp,
        "resumed": [],
        "finished": stamp if status == "complete" else None,
    }


def fabricate_run(
    out: Path,
    strategy: str,
    ablate: str,
    seed: int,
    scale: str = "smoke",
    budget: int | None = None,
    window: float | None = None,
    engine: str = Engine.pybullet.value,
    fitness: str = FitnessName.paper.value,
    **manifest_fields: Any,
) -> Path:
    """Write a complete synthetic run folder at ``out`` and return it."""
    settings = scale_settings(scale, engine)
    budget = int(settings["budget"] if budget is None else budget)
    window = float(settings["window"] if window is None else window)
    manifest_fields.setdefault("physics_step", settings["physics_step"])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    evaluations, generations, best = synthetic_logs(strategy, ablate, seed, budget, engine, fitness)
    atomic.atomic_write_parquet(out / layout.EVALUATIONS, evaluations)
    atomic.atomic_write_parquet(out / layout.GENERATIONS, generations)
    atomic.atomic_write_json(out / layout.BEST, best)
    atomic.atomic_write_json(
        out / layout.MANIFEST,
        manifest(
            strategy,
            ablate,
            seed,
            scale,
            budget,
            window,
            engine=engine,
            fitness=fitness,
            **manifest_fields,
        ),
    )
    return out
