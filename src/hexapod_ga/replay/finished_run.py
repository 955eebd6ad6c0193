"""A complete run folder, read for its best gait: the run's configuration and settings (from
``manifest.json``), the best genome and its fitness (``best.json``).

The replay and the robustness tests read a run through :func:`read_run`, before they simulate or
write anything; a folder that is not a complete run, or whose manifest or best gait is damaged,
raises ``RunFolderError`` saying why (the command names the folder and exits with code 2).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hexapod_ga.config.settings import RunConfig
from hexapod_ga.config.usage import UsageError
from hexapod_ga.evaluate.gait_evaluator import (
    EvaluationSettings,
    evaluation_settings,
    validate_genome,
)
from hexapod_ga.evolve.compose import run_config_from_dict
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.runfolder.occupancy import read_manifest

if TYPE_CHECKING:
    import pandas as pd


class RunFolderError(ValueError):
    """The folder given is not a complete run; the message says why."""


@dataclass(frozen=True)
class FinishedRun:
    """What a complete run folder says of its best gait: its config, settings, genome, fitness."""

    config: RunConfig
    settings: EvaluationSettings
    genome: np.ndarray
    own_fitness: float


def read_run(run_dir: Path | str) -> FinishedRun:
    """Read a complete run folder's manifest and best gait; RunFolderError if it is not one."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise RunFolderError("no such folder")
    for name in (layout.MANIFEST, layout.BEST):
        if not (run_dir / name).is_file():
            raise RunFolderError(f"it has no {name}")
    try:
        manifest = read_manifest(run_dir)
        best = atomic.read_json(run_dir / layout.BEST)
    except atomic.DamagedRunFile as exc:
        raise RunFolderError(str(exc)) from None
    if manifest.get("status") != "complete":
        raise RunFolderError(f"its manifest's status is {manifest.get('status')!r}, not 'complete'")
    try:
        cfg = run_config_from_dict(manifest["config"])
        settings = evaluation_settings(cfg)
        genome = validate_genome(np.asarray(best["genome"], dtype=float), settings.mantis)
        own_fitness = float(best["fitness"])
    except Exception as exc:  # a manifest or best.json this code cannot read: say what
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise RunFolderError(f"its manifest or best.json cannot be read ({first})") from None
    return FinishedRun(cfg, settings, genome, own_fitness)


def refusal(run_dir: Path | str, error: RunFolderError) -> UsageError:
    """A folder a command cannot take, as the user's mistake: ``RUN_DIR=... is not allowed``."""
    return UsageError("RUN_DIR", run_dir, f"a complete run folder ({error})")


def read_generations(run_dir: Path | str) -> pd.DataFrame | None:
    """The run's ``generations.parquet`` (None if it has none); RunFolderError if damaged."""
    path = Path(run_dir) / layout.GENERATIONS
    try:
        return atomic.read_parquet(path) if path.is_file() else None
    except atomic.DamagedRunFile as exc:
        raise RunFolderError(str(exc)) from None
