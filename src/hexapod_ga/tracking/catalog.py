"""One run folder at a glance: its state, setting, progress, cost and provenance; read only.

A folder is read from its manifest, an unfinished run's checkpoint (as data: its counters and
clocks) and one record of its journal, ``best.json`` and the footers and last row group of its
Parquet logs, never a whole ``evaluations.parquet``; nothing is written into it and its lock
is never taken: whether a process runs it is the kernel's answer
(:mod:`hexapod_ga.tracking.lock_view`).

===============  ===========================================================================
state            when
===============  ===========================================================================
``finished``     the manifest says complete and the run's outputs are there
``running``      a process holds the folder's lock (its pid, where the kernel gives it); a
                 run of an older version, whose pickle checkpoint is never read, without
                 its progress
``stopped``      a run that ended before its budget, resumable: at its last checkpoint, k of
                 n evaluations (0 if it stopped before its first)
``unreadable``   a file that is cut short or not what hexapod_ga wrote: the file is named
``empty``        no run in it yet
``unknown``      not finished, and whether a process runs it cannot be told (a network file
                 system that cannot say who locks it)
===============  ===========================================================================
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import asdict, dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from hexapod_ga.config import damage as damages
from hexapod_ga.config.settings import SIX_LEGS
from hexapod_ga.report.summaries.run_set import LEGS, MANIFEST_DEFAULTS
from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.atomic import UnreadableRunFile, read_json
from hexapod_ga.runfolder.checkpoint import read_checkpoint, refuse_old_checkpoint
from hexapod_ga.runfolder.journal import journal_dtype
from hexapod_ga.tracking.lock_view import Holder, LockTable
from hexapod_ga.tracking.run_size import generation_size, run_total

# what marks a folder as a run folder, and the layout's last folder (seed-N)
RUN_MARKS = (layout.MANIFEST, layout.CHECKPOINT, layout.OLD_CHECKPOINT, layout.JOURNAL, layout.LOCK)
SEED_FOLDER = re.compile(r"seed-\d+")
# a run folder's path under data/runs/ (hexapod_ga.runfolder.layout.RUN_DIR), from its end
RUN_PATH = re.compile(
    r"(?P<engine>[^/]+)/(?P<fitness>[^/]+)/(?P<scale>[^/]+)(?:/legs-(?P<legs>\d+))?"
    r"/(?P<strategy>[^/]+)/ablate-(?P<ablate>[^/]+)(?P<damage>/damage-\d+-[a-z]+-at-\d+)?"
    r"/seed-(?P<seed>\d+)$"
)
GENERATION_COLUMNS = ("evaluations", "best_so_far", *layout.CLOCK_COLUMNS)
ENGINE, FITNESS = ("sim", "engine"), ("fitness", "name")


class State(StrEnum):
    """What a run folder holds (the module's table)."""

    finished = "finished"
    running = "running"
    stopped = "stopped"
    unreadable = "unreadable"
    empty = "empty"
    unknown = "unknown"


@dataclass
class Entry:
    """One row of the catalog: a run, from its folder or from a study's summary.

    Attributes:
        path: the run folder (or, for a study's run, its summary folder and the run's path).
        state: :class:`State`.
        detail: the holder's pid, ``k of n``, the unreadable file, or why the state is unknown.
        evaluations: done (committed) so far; ``total``: at the run's end (whole generations
            of its ``budget``).
        best_fitness: the best so far (m); ``cpu_time``, ``wall_time``: the run's simulation CPU
            and wall seconds, over all its sessions.
        commit, dirty: the git commit the run was made with, and whether the tree was dirty.
        started, finished: ISO times from the manifest.
        summary: for a study's run, the summary folder that lists it (None: a run folder).
    """

    path: str
    state: State
    detail: str = ""
    engine: str | None = None
    fitness: str | None = None
    scale: str | None = None
    legs: int | None = None
    strategy: str | None = None
    ablate: str | None = None
    damage: str = "none"
    seed: int | None = None
    evaluations: int | None = None
    total: int | None = None
    budget: int | None = None
    best_fitness: float | None = None
    cpu_time: float | None = None
    wall_time: float | None = None
    commit: str | None = None
    dirty: bool | None = None
    started: str | None = None
    finished: str | None = None
    summary: str | None = None

    @property
    def status(self) -> str:
        """``finished``, ``running (pid 4242)``, ``stopped at 600 of 1500``,
        ``unreadable: manifest.json``, ``empty``, ``unknown (why)``."""
        if self.state is State.stopped:
            return f"stopped at {self.detail}"
        if self.state is State.unreadable:
            return f"unreadable: {self.detail}"
        return f"{self.state.value} ({self.detail})" if self.detail else self.state.value

    def record(self) -> dict[str, Any]:
        """The entry as plain values (JSON and CSV), ``status`` after ``state``."""
        values = asdict(self)
        values["state"] = self.state.value
        ordered = {name: values[name] for name in ("path", "state")}
        return ordered | {"status": self.status} | values


def read_run_folder(folder: Path, locks: LockTable) -> Entry:
    """The catalog's entry of one run folder; reads it, writes nothing, locks nothing."""
    folder = Path(folder)
    names = set(os.listdir(folder))
    entry = Entry(str(folder), State.empty, **identity_from_path(folder))
    try:
        manifest = _manifest(folder, names)
        if manifest is not None:
            _from_manifest(entry, manifest)
        holder = locks.holder(folder / layout.LOCK) if layout.LOCK in names else Holder(False)
        complete = manifest is not None and manifest.get("status") == "complete"
        if complete and not holder.held and set(layout.RUN_FILES.values()) <= names:
            _finished(entry, folder, manifest)
        elif holder.held or manifest is not None or _started(names):
            _unfinished(entry, folder, names, manifest, holder)
    except UnreadableRunFile as damaged:
        entry.state, entry.detail = State.unreadable, damaged.path.name
    return entry


def identity_from_path(folder: Path) -> dict[str, Any]:
    """What a run folder's path says of its run (``data/runs/{engine}/.../seed-{seed}``)."""
    match = RUN_PATH.search(Path(folder).as_posix())
    if match is None:
        return {}
    found = match.groupdict()
    return {
        "engine": found["engine"],
        "fitness": found["fitness"],
        "scale": found["scale"],
        "legs": int(found["legs"] or SIX_LEGS),
        "strategy": found["strategy"],
        "ablate": found["ablate"],
        "damage": damages.of_folder(found["damage"]).text if found["damage"] else damages.NONE,
        "seed": int(found["seed"]),
    }


def _started(names: set[str]) -> bool:
    return bool(names & {layout.CHECKPOINT, layout.OLD_CHECKPOINT, layout.JOURNAL})


def _manifest(folder: Path, names: set[str]) -> dict[str, Any] | None:
    if layout.MANIFEST not in names:
        return None
    manifest = read_json(folder / layout.MANIFEST)
    if not isinstance(manifest, dict) or not isinstance(manifest.get("config"), dict):
        raise UnreadableRunFile(folder / layout.MANIFEST, "not a manifest of hexapod_ga")
    return manifest


def _from_manifest(entry: Entry, manifest: dict[str, Any]) -> None:
    config = manifest["config"]
    entry.engine = str(_setting(config, ENGINE))
    entry.fitness = str(_setting(config, FITNESS))
    entry.scale = _text(config.get("scale"))
    entry.legs = int(_setting(config, LEGS))
    entry.strategy = _text(_get(config, "strategy", "name"))
    entry.ablate = _text(config.get("ablate"))
    entry.damage = damage_text(config.get("damage"))
    entry.seed = None if config.get("seed") is None else int(config["seed"])
    entry.budget = None if config.get("budget") is None else int(config["budget"])
    git = manifest.get("git") or {}
    entry.commit, entry.dirty = git.get("commit"), git.get("dirty")
    entry.started, entry.finished = manifest.get("started"), manifest.get("finished")


def damage_text(damage: Any) -> str:
    """The run's leg failure (its config's ``damage``) as the sweep writes it, ``1@600`` or
    ``none``; one the project would not write, as it stands (``leg 2 at 0.5``)."""
    try:
        return damages.text_of(damage)
    except (KeyError, TypeError, ValueError):
        return " ".join(f"{key} {value}" for key, value in damage.items())


def _finished(entry: Entry, folder: Path, manifest: dict[str, Any]) -> None:
    entry.state = State.finished
    best = read_json(folder / layout.BEST)
    if not isinstance(best, dict) or "fitness" not in best:
        raise UnreadableRunFile(
            folder / layout.BEST, "not the best gait of a run: it has no fitness"
        )
    fitness = best["fitness"]
    if isinstance(fitness, bool) or not isinstance(fitness, int | float):
        raise UnreadableRunFile(folder / layout.BEST, f"its fitness is {fitness!r}, not a number")
    entry.best_fitness = float(fitness)
    last = last_generation(folder / layout.GENERATIONS)
    check_parquet_tail(folder / layout.EVALUATIONS)
    entry.evaluations = int(last.get("evaluations", manifest.get("evaluations") or 0))
    entry.total = entry.evaluations
    entry.cpu_time = last.get("cpu_time", manifest.get("simulation_cpu_seconds"))
    entry.wall_time = last.get("wall_time")


def last_generation(path: Path) -> dict[str, Any]:
    """The last row of ``generations.parquet``'s evaluations, best so far and clocks, from its
    footer: each of these columns only grows down the table (the clocks go on over a run's
    sessions), so the largest value of its last row group, which the footer's statistics hold,
    is its last row's. A footer without them: the last row group read."""
    try:
        metadata = pq.read_metadata(path)
        group = metadata.row_group(metadata.num_row_groups - 1) if metadata.num_row_groups else None
        last = {}
        for i in range(group.num_columns if group is not None else 0):
            column = group.column(i)
            if column.path_in_schema in GENERATION_COLUMNS:
                stats = column.statistics
                if stats is None or not stats.has_min_max:
                    return _last_row(path)
                last[column.path_in_schema] = stats.max
    except (pa.ArrowException, OSError) as exc:
        raise UnreadableRunFile(path, f"not a Parquet table hexapod_ga wrote ({exc})") from None
    return last


def _last_row(path: Path) -> dict[str, Any]:
    parquet = pq.ParquetFile(path)
    present = [name for name in GENERATION_COLUMNS if name in parquet.schema_arrow.names]
    groups = parquet.metadata.num_row_groups
    table = parquet.read_row_group(groups - 1, columns=present, use_threads=False)
    return {name: table.column(name)[-1].as_py() for name in present} if table.num_rows else {}


PARQUET_MAGIC = b"PAR1"


def check_parquet_tail(path: Path) -> None:
    """That a Parquet file ends as one does (its footer's length, then ``PAR1``) and its footer
    fits in it: a file cut short does not. Eight bytes read; ``UnreadableRunFile`` if not."""
    try:
        with open(path, "rb") as file:
            size = file.seek(0, os.SEEK_END)
            file.seek(max(size - 8, 0))
            tail = file.read(8)
    except OSError as exc:
        raise UnreadableRunFile(path, f"cannot be read ({exc.strerror})") from None
    if len(tail) < 8 or tail[4:] != PARQUET_MAGIC or int.from_bytes(tail[:4], "little") > size - 12:
        raise UnreadableRunFile(path, "not a whole Parquet table: cut short or overwritten")


# A running run of an older version, whose checkpoint (a pickle) is never read
OLD_CHECKPOINT_NOTE = f"its {layout.OLD_CHECKPOINT} of an older version not read"


def _holder_text(holder: Holder) -> str:
    return "" if holder.pid is None else f"pid {holder.pid}"


def _unfinished(entry, folder, names, manifest, holder: Holder) -> None:
    """A run not finished: running, stopped at its last checkpoint, or unknown. Its progress
    and clocks are its checkpoint's, read as data (``read_checkpoint`` without an allow-list
    decodes no object); none yet: 0 evaluations. A checkpoint of a version before this one's
    format (``checkpoint.pkl``, a pickle) is never read: the run is running if its process
    holds it (an older version's, its progress not known here), else unreadable."""
    if layout.OLD_CHECKPOINT in names:
        if holder.held:
            entry.state = State.running
            entry.detail = "; ".join(filter(None, (_holder_text(holder), OLD_CHECKPOINT_NOTE)))
            return
        refuse_old_checkpoint(folder)
    config = (manifest or {}).get("config")
    if layout.CHECKPOINT in names:
        checkpoint = read_checkpoint(folder / layout.CHECKPOINT)
        config = checkpoint.config if config is None else config
        run = checkpoint.run
        entry.evaluations = run["evaluations"]
        best = run.get("best_fitness")
        entry.best_fitness = best if isinstance(best, float) and math.isfinite(best) else None
        entry.cpu_time, entry.wall_time = run.get("cpu_time"), run.get("wall_time")
        check_journal(folder / layout.JOURNAL, entry.legs or SIX_LEGS, entry.evaluations)
    else:
        entry.evaluations = 0
    per_generation = None if config is None else generation_size(config)
    if per_generation:
        entry.total = run_total(config, per_generation)
    if holder.held:
        entry.state, entry.detail = State.running, _holder_text(holder)
    elif holder.held is None:
        entry.state, entry.detail = State.unknown, holder.reason
    else:
        entry.state = State.stopped
        entry.detail = f"{entry.evaluations} of {'?' if entry.total is None else entry.total}"


def check_journal(path: Path, legs: int, committed: int) -> None:
    """That a journal holds the ``committed`` records its checkpoint counts, the last of them
    evaluation ``committed - 1``: its size, and one record read. ``UnreadableRunFile`` if not."""
    if committed == 0:
        return
    dtype = journal_dtype(legs)
    size = path.stat().st_size if path.is_file() else 0
    if size < committed * dtype.itemsize:
        raise UnreadableRunFile(path, f"{size // dtype.itemsize} whole records of {committed}")
    last = np.fromfile(path, dtype=dtype, count=1, offset=(committed - 1) * dtype.itemsize)
    if int(last["evaluation"][0]) != committed - 1:
        raise UnreadableRunFile(
            path, f"its record {committed - 1} is not evaluation {committed - 1}"
        )


def checkpoint_rows(folder: Path) -> list[dict[str, Any]]:
    """The generation rows of an unfinished run's checkpoint (those ``generations.parquet``
    will start with), read as data; none before its first checkpoint."""
    path = Path(folder) / layout.CHECKPOINT
    if not path.is_file():
        return []
    return list(read_checkpoint(path).run.get("generation_rows", []))


def _setting(config: dict[str, Any], keys: tuple[str, ...]) -> Any:
    """A value of a manifest's config, or its default where a manifest from before the key
    existed names none (the report's :data:`MANIFEST_DEFAULTS`)."""
    value = _get(config, *keys)
    return MANIFEST_DEFAULTS[keys] if value is None else value


def _get(config: dict[str, Any], *keys: str) -> Any:
    value: Any = config
    for key in keys:
        if not isinstance(value, dict):
            return None
        value = value.get(key)
    return value


def _text(value: Any) -> str | None:
    return None if value is None else str(value)


# folders a catalog never looks into: Hydra's and Snakemake's records, caches
SKIPPED = frozenset({".hydra", ".snakemake", ".git", "__pycache__", ".venv", "node_modules"})
SUMMARY_META = "meta.json"  # hexapod_ga.report.summaries.summary_layout.SUMMARY_FILES["meta"]


def find_folders(root: Path) -> tuple[list[Path], list[Path]]:
    """The run folders and the summary folders (a ``meta.json`` of a study) under ``root``, each
    in path order; a run folder is not looked into."""
    runs: list[Path] = []
    summaries: list[Path] = []
    for folder, subfolders, files in os.walk(root):
        names = set(files) | set(subfolders)
        here = Path(folder)
        if names & set(RUN_MARKS) or SEED_FOLDER.fullmatch(here.name):
            runs.append(here)
            subfolders[:] = []
            continue
        if SUMMARY_META in files:
            summaries.append(here)
        subfolders[:] = sorted(name for name in subfolders if name not in SKIPPED)
    return sorted(runs), sorted(summaries)
