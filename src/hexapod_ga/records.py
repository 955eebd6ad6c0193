"""The run folder: the only module that writes it.

=========================  ==================================================================
file                        what
=========================  ==================================================================
``evaluations.parquet``     one row per simulated gait (written when the run completes)
``generations.parquet``     one row per effective generation (50 evaluations)
``best.json``               the best gait found: genome, fitness, where it was found
``manifest.json``           resolved config, git commit and dirtiness, lock hash, versions,
                            host, times, status (running, complete, failed)
``checkpoint.pkl``          the run's state after its last generation (while running)
``evaluations.journal``     evaluations so far, fixed-size binary records (while running)
``.hydra/``                 Hydra's record of how the run was composed
``robustness.parquet``      the best gait re-simulated under changed conditions, one row per
                            test (``python -m hexapod_ga.robustness``)
=========================  ==================================================================

Every file is written atomically (a temporary file in the same folder, flushed, fsynced, then
renamed over the target), so a crash never leaves a half file. The one exception by design is the
journal, which is append-only: the checkpoint records how many of its records are committed, and
a resumed run truncates whatever a crash left beyond that, so a torn last record is harmless.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import hashlib
import importlib.metadata
import json
import os
import pickle
import platform
import socket
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from hexapod_ga import robot

EVALUATIONS = "evaluations.parquet"
GENERATIONS = "generations.parquet"
BEST = "best.json"
MANIFEST = "manifest.json"
CHECKPOINT = "checkpoint.pkl"
JOURNAL = "evaluations.journal"
# written by `python -m hexapod_ga.replay` (hexapod_ga.replay)
RECORDING = "best.rrd"
GAIT_JSON = "gait.json"
GAIT_PARQUET = "gait.parquet"
CONTACTS = "contacts.parquet"
# written by `python -m hexapod_ga.robustness` (hexapod_ga.robustness)
ROBUSTNESS = "robustness.parquet"

JOURNAL_DTYPE = np.dtype(
    [
        ("evaluation", "<i8"),
        ("generation", "<i8"),
        ("scored_leg", "<i8"),
        ("fitness", "<f8"),
        ("genome", "<f8", (robot.GENOME_SIZE,)),
    ]
)
PACKAGES = (
    "hexapod_ga",
    "pybullet",
    "numpy",
    "scipy",
    "pandas",
    "pyarrow",
    "hydra-core",
    "omegaconf",
    "snakemake",
    "seaborn",
    "matplotlib",
    "rerun-sdk",
)


_UMASK = os.umask(0)
os.umask(_UMASK)


# -- atomic writes ------------------------------------------------------------------------
def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never half."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the file the usual mode
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def atomic_write_json(path: Path, obj: Any) -> None:
    atomic_write_bytes(path, (json.dumps(obj, indent=2, sort_keys=False) + "\n").encode())


def atomic_write_parquet(path: Path, frame: pd.DataFrame) -> None:
    """Parquet, zstd-compressed, one chunk per column so the bytes depend only on the data."""
    table = pa.Table.from_pandas(frame, preserve_index=False).combine_chunks()
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink, compression="zstd")
    atomic_write_bytes(path, sink.getvalue().to_pybytes())


def atomic_write_pickle(path: Path, obj: Any) -> None:
    atomic_write_bytes(path, pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL))


def read_pickle(path: Path) -> Any:
    with open(path, "rb") as f:
        return pickle.load(f)


def check_writable(folder: Path) -> None:
    """Raise OSError unless ``folder`` exists or can be made, and a file can be written in it."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".write-test.", dir=folder)
    os.close(fd)
    os.unlink(tmp)


# -- the evaluation journal ---------------------------------------------------------------
class Journal:
    """Append-only fixed-size records of evaluations, committed by the checkpoint's count."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    def truncate(self, n_records: int) -> None:
        """Keep the first ``n_records`` (creating the file if needed), drop anything after."""
        if not self.path.exists():
            if n_records:
                raise FileNotFoundError(f"{self.path} is missing but the checkpoint needs it")
            self.path.touch()
            return
        size = self.path.stat().st_size
        if size < n_records * JOURNAL_DTYPE.itemsize:
            raise ValueError(f"{self.path} holds fewer records than the checkpoint says")
        os.truncate(self.path, n_records * JOURNAL_DTYPE.itemsize)

    def append(self, records: np.ndarray) -> None:
        with open(self.path, "ab") as f:
            f.write(records.astype(JOURNAL_DTYPE, copy=False).tobytes())
            f.flush()
            os.fsync(f.fileno())

    def read(self) -> np.ndarray:
        return np.fromfile(self.path, dtype=JOURNAL_DTYPE)

    def remove(self) -> None:
        with contextlib.suppress(FileNotFoundError):
            self.path.unlink()


def journal_records(
    first_evaluation: int, generation: int, scored_leg: np.ndarray, fitness, genomes
) -> np.ndarray:
    n = len(fitness)
    rec = np.empty(n, dtype=JOURNAL_DTYPE)
    rec["evaluation"] = np.arange(first_evaluation, first_evaluation + n)
    rec["generation"] = generation
    rec["scored_leg"] = scored_leg
    rec["fitness"] = fitness
    rec["genome"] = np.asarray(genomes).reshape(n, robot.GENOME_SIZE)
    return rec


def evaluations_frame(
    records: np.ndarray, strategy: str, ablate: str, seed: int, effective_generation: int
) -> pd.DataFrame:
    """The ``evaluations.parquet`` table from journal records."""
    columns: dict[str, Any] = {
        "evaluation": records["evaluation"],
        "generation": records["generation"],
        "effective_generation": records["evaluation"] // effective_generation,
        "fitness": records["fitness"],
        "scored_leg": records["scored_leg"],
    }
    genome = records["genome"]
    for i, name in enumerate(robot.genome_column_names()):
        columns[name] = genome[:, i]
    frame = pd.DataFrame(columns)
    frame["strategy"] = strategy
    frame["ablate"] = ablate
    frame["seed"] = np.int64(seed)
    return frame


# -- the manifest -------------------------------------------------------------------------
def now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def git_state(repo: Path = robot.REPO_ROOT) -> dict[str, Any]:
    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(
                ["git", "-C", str(repo), *args], capture_output=True, text=True, timeout=10
            )
        except (OSError, subprocess.TimeoutExpired):
            return None
        return out.stdout.strip() if out.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    status = git("status", "--porcelain", "--untracked-files=no")
    return {"commit": commit, "dirty": None if status is None else bool(status)}


def environment_lock_hash(repo: Path = robot.REPO_ROOT) -> str | None:
    lock = repo / "environment.lock"
    return hashlib.sha256(lock.read_bytes()).hexdigest() if lock.exists() else None


def package_versions() -> dict[str, str | None]:
    versions: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def new_manifest(config: dict[str, Any]) -> dict[str, Any]:
    return {
        "status": "running",
        "config": config,
        "command": [sys.executable, "-m", "hexapod_ga", *sys.argv[1:]],
        "git": git_state(),
        "environment_lock_sha256": environment_lock_hash(),
        "packages": package_versions(),
        "python": sys.version.split()[0],
        "host": {"name": socket.gethostname(), "platform": platform.platform()},
        "started": now(),
        "resumed": [],
        "finished": None,
        "evaluations": 0,
    }


def read_json(path: Path) -> Any:
    with open(path) as f:
        return json.load(f)
