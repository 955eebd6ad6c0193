"""What a run folder holds, and whether a configuration may run in it; read only.

The run command checks a folder with :func:`check_occupancy` before it, or Hydra, writes anything
in it: a folder holding a run of another configuration (complete, in progress, or stopped before
its first checkpoint) is refused with one line, and left byte for byte as it was; so is a folder
whose manifest, checkpoint or journal is unreadable, or where a file the run writes in place (its
lock, its journal, Hydra's record, its log) is a link or a folder. The run loop checks again once
it holds the folder's lock.
"""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Any

from hexapod_ga.config.robot import SIX_LEGS
from hexapod_ga.config.usage import UsageError
from hexapod_ga.runfolder import schemas
from hexapod_ga.runfolder.atomic import UnreadableRunFile
from hexapod_ga.runfolder.checkpoint import read_checkpoint, refuse_old_checkpoint
from hexapod_ga.runfolder.contents import check_arrays, check_file, read_json
from hexapod_ga.runfolder.journal import Journal
from hexapod_ga.runfolder.layout import CHECKPOINT, JOURNAL, LOCK, MANIFEST, RUN_FILES

# Keys of the resolved configuration that do not change a run's numbers: a run may be resumed or
# asked for again with others (more workers, no progress line, watched live or not, the folder
# named another way)
NOT_RESULT_KEYS = ("out", "progress", "workers", "viewer")


# What a run writes in place, not atomically: its lock, its journal, Hydra's record and the log
# (conf/config.yaml: hydra.output_subdir, and the job's name). A link there would be written
# through, a folder would stop the run midway: either is refused before anything is written.
HYDRA = ".hydra"
WRITTEN_IN_PLACE = (
    LOCK,
    JOURNAL,
    *(f"{HYDRA}/{name}.yaml" for name in ("config", "hydra", "overrides")),
    "evolve.log",
)
WRITES_ITSELF = "remove it: the run writes this file itself"


def check_places(run_dir: Path) -> None:
    """``UnreadableRunFile`` if a file the run writes in place is a link or a folder, or Hydra's
    folder is a link or a file."""
    hydra = Path(run_dir) / HYDRA
    if hydra.is_symlink() or (hydra.exists() and not hydra.is_dir()):
        what = "a symbolic link" if hydra.is_symlink() else "a file"
        raise UnreadableRunFile(hydra, f"{what} where Hydra writes its folder", WRITES_ITSELF)
    for name in WRITTEN_IN_PLACE:
        check_file(Path(run_dir) / name, WRITES_ITSELF)


def result_config(config: dict[str, Any]) -> dict[str, Any]:
    """A resolved configuration without :data:`NOT_RESULT_KEYS`."""
    return {key: value for key, value in config.items() if key not in NOT_RESULT_KEYS}


class Occupancy(StrEnum):
    """What a run folder holds, for the configuration that asks."""

    empty = "empty"  # no run: a new one starts
    in_progress = "in progress"  # this run, stopped with a checkpoint: it resumes
    complete = "complete"  # this run, complete: nothing to do


def difference(held: Any, asked: Any, key: str = "") -> str:
    """The first key where two resolved configurations differ, e.g. ``strategy.name is coev
    there, decentralized here``."""
    if isinstance(held, dict) and isinstance(asked, dict):
        for name in [*held, *(k for k in asked if k not in held)]:
            if held.get(name) != asked.get(name):
                return difference(held.get(name), asked.get(name), f"{key}.{name}".lstrip("."))
    return f"{key or 'the configuration'} is {held} there, {asked} here"


def read_manifest(run_dir: Path, shape: schemas.Shape = schemas.MANIFEST) -> dict[str, Any] | None:
    """The folder's ``manifest.json`` (None if it has none); ``UnreadableRunFile`` if it is not a
    manifest that hexapod_ga wrote, as far as ``shape`` (what the door reads of it) says."""
    path = Path(run_dir) / MANIFEST
    if not (path.exists() or path.is_symlink()):
        return None
    return read_json(path, shape)  # a folder or a link there is a broken file, not absence


def check_occupancy(run_dir: Path, config: dict[str, Any]) -> Occupancy:
    """What ``run_dir`` holds for the resolved ``config``.

    Raises:
        UsageError: the folder holds a run of another configuration (key ``out``).
        UnreadableRunFile: its manifest, checkpoint or journal is unreadable.
    """
    run_dir = Path(run_dir)
    check_places(run_dir)
    manifest = read_manifest(run_dir)
    refuse_old_checkpoint(run_dir)
    checkpoint_path = run_dir / CHECKPOINT
    exists = checkpoint_path.exists() or checkpoint_path.is_symlink()
    if exists:  # every byte of it, not only what the checks below read, before a write
        check_arrays(checkpoint_path, what="a checkpoint")
    checkpoint = read_checkpoint(checkpoint_path) if exists else None
    complete = (
        manifest is not None
        and manifest.get("status") == "complete"
        and all((run_dir / name).exists() for name in RUN_FILES.values())
    )
    held = [
        (CHECKPOINT, checkpoint and checkpoint.config, "a run in progress"),
        (MANIFEST, manifest and manifest["config"], "a complete run" if complete else "a run"),
    ]
    asked = result_config(config)
    for name, held_config, what in held:
        if held_config is not None and result_config(held_config) != asked:
            raise UsageError(
                "out",
                run_dir,
                f"it holds {what} ({name}) of another configuration "
                f"({difference(result_config(held_config), asked)}); choose another out= or "
                "remove the folder",
            )
    if complete:
        return Occupancy.complete
    if checkpoint is None:
        return Occupancy.empty
    # a resume reads the journal's committed records: broken, it is named now. Their layout
    # is the robot's (a six-legged run's config names no robot)
    evaluations, budget = checkpoint.run["evaluations"], config["budget"]
    if evaluations > budget:  # its config is this run's (checked above)
        raise UnreadableRunFile(
            checkpoint_path, f"it counts {evaluations} evaluations, past the budget of {budget}"
        )
    legs = int((config.get("robot") or {}).get("legs", SIX_LEGS))
    Journal(run_dir / JOURNAL, legs).check(evaluations)
    return Occupancy.in_progress
