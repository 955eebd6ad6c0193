"""A complete run folder, read for its best gait: the run's configuration and settings (from
``manifest.json``), the best genome and its fitness (``best.json``).

The replay and the robustness tests read a run through :func:`read_run`, before they simulate or
write anything; a folder that is not a complete run (its status, read first), or whose manifest
or best gait is not what hexapod_ga wrote (``hexapod_ga.runfolder.schemas``: what each may hold),
or whose manifest's configuration is not one a run may have (``check_run_config``), raises
``RunFolderError`` saying why (the command names the folder and exits with code 2); so does a
folder in the place of a file the command writes (:func:`check_outputs`).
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
from hexapod_ga.evolve.run_checks import check_run_config
from hexapod_ga.runfolder import atomic, contents, layout, schemas, tables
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
        if not ((run_dir / name).exists() or (run_dir / name).is_symlink()):
            raise RunFolderError(f"it has no {name}")
    try:
        # its status first: a run in progress is named as one, whatever else it holds yet
        manifest = read_manifest(run_dir, schemas.STATUS)
        if manifest["status"] != "complete":
            raise RunFolderError(f"its manifest's status is {manifest['status']!r}, not 'complete'")
        contents.hold(run_dir / layout.MANIFEST, manifest, schemas.RESULTS_MANIFEST)
        best = contents.read_json(run_dir / layout.BEST, schemas.BEST)
        cfg = _config(run_dir / layout.MANIFEST, manifest["config"])
        settings = evaluation_settings(cfg)
        try:
            genome = validate_genome(np.asarray(best["genome"], dtype=float), settings.mantis)
        except ValueError as exc:
            raise atomic.UnreadableRunFile(run_dir / layout.BEST, _first_line(exc)) from None
    except atomic.UnreadableRunFile as exc:
        raise RunFolderError(str(exc)) from None
    return FinishedRun(cfg, settings, genome, float(best["fitness"]))


def _config(path: Path, resolved: dict) -> RunConfig:
    """The run's typed config from its manifest's; ``UnreadableRunFile`` if no run has it."""
    try:
        cfg = run_config_from_dict(resolved)
        check_run_config(cfg)
    except Exception as exc:  # any of OmegaConf's or the checks' refusals: say which
        raise atomic.UnreadableRunFile(
            path, f"its config is not a run's: {_first_line(exc)}"
        ) from None
    return cfg


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0][:200] if text else type(exc).__name__


def check_outputs(run_dir: Path | str, names: tuple[str, ...]) -> None:
    """RunFolderError if a folder (or anything but a file or a link, which an atomic write
    replaces) stands where the command writes one of ``names``."""
    for name in names:
        path = Path(run_dir) / name
        if path.is_symlink():
            continue
        try:
            contents.check_file(path, "remove it: the command writes this file itself")
        except atomic.UnreadableRunFile as exc:
            raise RunFolderError(str(exc)) from None


def refusal(run_dir: Path | str, error: RunFolderError) -> UsageError:
    """A folder a command cannot take, as the user's mistake: ``RUN_DIR=... is not allowed``."""
    return UsageError("RUN_DIR", run_dir, f"a complete run folder ({error})")


def read_generations(run_dir: Path | str) -> pd.DataFrame | None:
    """The run's ``generations.parquet`` (None if it has none); RunFolderError if it is not
    what hexapod_ga wrote."""
    path = Path(run_dir) / layout.GENERATIONS
    try:
        exists = path.exists() or path.is_symlink()
        return tables.read_table(path, schemas.GENERATIONS) if exists else None
    except atomic.UnreadableRunFile as exc:
        raise RunFolderError(str(exc)) from None
