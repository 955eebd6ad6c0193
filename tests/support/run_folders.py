"""Run folders for the tests of the commands' refusals, made without a simulation: a complete run,
a run killed after a checkpoint, a complete run whose manifest is cut short, a killed run whose
journal is cut short, an empty folder.

Each holds what a real one holds (the manifest and checkpoint the run loop writes, Hydra's
``.hydra/`` files and log, the lock file); the tables are placeholders, as no refusal reads them.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.evolve.run_state import RunState, write_state
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.runfolder.checkpoint import NOTHING
from hexapod_ga.runfolder.journal import Journal, journal_dtype, journal_records
from hexapod_ga.runfolder.manifest import new_manifest, now

BENCHMARKS = robot.REPO_ROOT / "benchmarks"


@dataclass(frozen=True)
class RunFolders:
    root: Path
    # complete, half, cut, cut_journal (half's, its journal cut short), empty; and damage: the
    # cut manifest's problem
    paths: dict[str, str]


def _hydra_files(folder: Path, overrides: list[str]) -> None:
    (folder / ".hydra").mkdir(parents=True)
    (folder / ".hydra" / "config.yaml").write_text("# the composed config\n")
    (folder / ".hydra" / "overrides.yaml").write_text("".join(f"- {o}\n" for o in overrides))
    (folder / "evolve.log").write_text("[2026-01-01 00:00:00,000][hexapod_ga][INFO] - a run\n")
    (folder / layout.LOCK).write_text("12345\n")


def _resolved(overrides: list[str]) -> dict:
    return to_run_config(compose_config(overrides))[1]


def complete_run(folder: Path, *overrides: str) -> None:
    """A complete run's folder: its manifest says complete, its outputs exist."""
    resolved = _resolved([*overrides, f"out={folder}"])
    _hydra_files(folder, list(overrides))
    manifest = new_manifest(resolved) | {"status": "complete", "finished": now()}
    atomic.atomic_write_json(folder / layout.MANIFEST, manifest)
    for name in (layout.EVALUATIONS, layout.GENERATIONS):
        (folder / name).write_bytes(b"PAR1 a table PAR1")
    genome = robot.mantis().reference_gait().tolist()
    atomic.atomic_write_json(folder / layout.BEST, {"fitness": 1.0, "genome": genome})


def half_run(folder: Path, *overrides: str) -> None:
    """A run killed after a checkpoint: its manifest says running; checkpoint and journal kept."""
    resolved = _resolved([*overrides, f"out={folder}"])
    _hydra_files(folder, list(overrides))
    atomic.atomic_write_json(folder / layout.MANIFEST, new_manifest(resolved))
    state = RunState(strategy={}, evaluations=50)
    write_state(folder / layout.CHECKPOINT, resolved, state, NOTHING)
    genomes = np.repeat(robot.mantis().standing_genome()[None], 50, axis=0)
    records = journal_records(0, 0, np.full(50, -1), np.zeros(50), genomes, 0, 130, False)
    Journal(folder / layout.JOURNAL).append(records)


def cut_manifest(folder: Path) -> str:
    """Cut the folder's manifest inside a string; the problem ``read_json`` names."""
    path = folder / layout.MANIFEST
    text = path.read_text()
    start = text.index('"complete"')
    path.write_text(text[: start + 4])
    line = text[:start].count("\n") + 1
    column = start - text.rfind("\n", 0, start)
    return f"Unterminated string starting at: line {line} column {column}"


def make_run_folders(root: Path) -> RunFolders:
    names = ("complete", "half", "cut", "cut_journal", "empty")
    paths = {name: root / name for name in names}
    complete_run(paths["complete"], "strategy=coev", "scale=smoke")
    half_run(paths["half"], "scale=smoke")
    shutil.copytree(paths["complete"], paths["cut"])
    damage = cut_manifest(paths["cut"])
    shutil.copytree(paths["half"], paths["cut_journal"])
    os.truncate(paths["cut_journal"] / layout.JOURNAL, 10 * journal_dtype().itemsize + 7)
    paths["empty"].mkdir()
    return RunFolders(root, {name: str(path) for name, path in paths.items()} | {"damage": damage})


def files_and_hashes(folder: Path) -> dict[str, str]:
    """Every file under ``folder`` (its path relative to it) and its sha256."""
    folder = Path(folder)
    return {
        path.relative_to(folder).as_posix(): hashlib.sha256(path.read_bytes()).hexdigest()
        for path in sorted(folder.rglob("*"))
        if path.is_file()
    }


def load_benchmark(name: str):
    """``benchmarks/NAME.py`` as a module, as ``python benchmarks/NAME.py`` imports it."""
    if str(BENCHMARKS) not in sys.path:
        sys.path.insert(0, str(BENCHMARKS))  # the scripts import their `common` module
    module_name = f"benchmark_{name}"
    if module_name not in sys.modules:
        spec = importlib.util.spec_from_file_location(module_name, BENCHMARKS / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[module_name] = module  # before it runs: its dataclasses look it up
        spec.loader.exec_module(module)
    return sys.modules[module_name]
