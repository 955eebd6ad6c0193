"""The run folder: the only module that writes it.

=========================  ==================================================================
file                        what
=========================  ==================================================================
``evaluations.parquet``     one row per simulated gait (written when the run completes)
``generations.parquet``     one row per effective generation (50 evaluations)
``best.json``               the best gait found: genome, fitness, where it was found
``manifest.json``           resolved config, git commit and dirtiness, lock hash, versions,
                            host, times, status (running, complete, failed)
``checkpoint.pkl``          the run's state after its last generation (while running): a
                            header (magic, length, sha256) and the pickle
``evaluations.journal``     evaluations so far, fixed-size binary records (while running)
``.lock``                   the pid of the process that runs (or last ran) the folder; a run
                            holds an exclusive ``flock`` on it for its lifetime
``.hydra/``                 Hydra's record of how the run was composed
``robustness.parquet``      the best gait re-simulated under changed conditions, one row per
                            test (``python -m hexapod_ga.robustness``)
=========================  ==================================================================

Every file is written atomically (a temporary file in the same folder, flushed, fsynced, then
renamed over the target), so a crash never leaves a half file. The one exception by design is the
journal, which is append-only: the checkpoint records how many of its records are committed, and
a resumed run truncates whatever a crash left beyond that, so a torn last record is harmless.

A file damaged from outside (cut short, overwritten, not what hexapod_ga wrote) raises
``DamagedRunFile``, which names the file, what is wrong and what to do, before anything is read
from it into the run. A folder another live process runs raises ``RunFolderBusy``.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import errno
import fcntl
import hashlib
import importlib.metadata
import json
import logging
import os
import pickle
import platform
import socket
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from hexapod_ga import robot

if TYPE_CHECKING:
    import pandas as pd

log = logging.getLogger("hexapod_ga")

EVALUATIONS = "evaluations.parquet"
GENERATIONS = "generations.parquet"
BEST = "best.json"
MANIFEST = "manifest.json"
CHECKPOINT = "checkpoint.pkl"
JOURNAL = "evaluations.journal"
LOCK = ".lock"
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
        ("ending", "<i1"),  # hexapod_ga.sim.Ending.code
        ("end_step", "<i4"),  # window steps simulated
        ("reused", "?"),  # the fitness of an earlier, bit-identical gait of the run, not simulated
    ]
)
PACKAGES = (
    "hexapod_ga",
    "pybullet",
    "mujoco",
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

# What to do about a damaged file of a run in progress: the checkpoint and the journal go together
_START_AGAIN = "remove it and {other} to start the run again"
REMEDIES = {
    CHECKPOINT: _START_AGAIN.format(other=JOURNAL) + ", or restore it from a backup",
    JOURNAL: _START_AGAIN.format(other=CHECKPOINT),
}


class DamagedRunFile(ValueError):
    """A file of a run folder that is cut short or is not what hexapod_ga wrote.

    Args:
        path: the file.
        problem: what is wrong with it, e.g. ``"cut short: 1200 of 2400 bytes"``.
        remedy: what the user can do, e.g. ``"remove it and ... to start the run again"``.
    """

    def __init__(self, path: Path, problem: str, remedy: str | None = None) -> None:
        self.path, self.problem = Path(path), problem
        self.remedy = remedy or REMEDIES.get(self.path.name, "restore it from a backup")
        super().__init__(f"{path} is damaged ({problem}); {self.remedy}")


class RunFolderBusy(RuntimeError):
    """Another live process holds the run folder's lock."""

    def __init__(self, run_dir: Path, pid: int | None) -> None:
        self.run_dir, self.pid = Path(run_dir), pid
        holder = f"pid {pid}" if pid is not None else "pid unknown"
        super().__init__(
            f"{run_dir} is being run by another process ({holder}); "
            "wait for it or choose another out="
        )


# -- one process per run folder -----------------------------------------------------------
_NO_LOCKS = {errno.ENOLCK, errno.ENOSYS, errno.EOPNOTSUPP}


class RunFolderLock:
    """An exclusive ``flock`` on ``.lock`` in a run folder, held until released or the process ends.

    The kernel drops the lock when the process dies, however it dies, so a lock file left by a
    killed run never blocks its resume: only a live holder does. The file stays in the folder
    after the run (removing it would let a process that opened it just before lock a file no
    longer in the folder, beside one that locks a new file); what it holds is the pid of the last
    holder, for the message of a second process. Workers (spawned) do not inherit it.

    Use :meth:`hold`: within one process, holding a folder again is a no-op, so that the command
    line can take the lock before Hydra writes into the folder and the run loop take it again.
    """

    _held: dict[Path, RunFolderLock] = {}

    def __init__(self, run_dir: Path) -> None:
        self.run_dir = Path(run_dir)
        self.path = self.run_dir / LOCK
        self._fd: int | None = None

    @classmethod
    def hold(cls, run_dir: Path) -> RunFolderLock:
        """Lock ``run_dir`` (made if missing) for this process, or raise ``RunFolderBusy``."""
        key = Path(run_dir).resolve()
        if key not in cls._held:
            lock = cls(run_dir)
            lock._acquire()
            cls._held[key] = lock
        return cls._held[key]

    def _acquire(self) -> None:
        self.run_dir.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno in _NO_LOCKS:
                # a cluster file system mounted without flock support (Lustre without -o flock):
                # refusing would stop every run there, so run as before, unguarded, and say so
                log.warning(
                    "%s: cannot lock %s (%s); not guarding against a second process",
                    self.run_dir,
                    self.path,
                    exc.strerror,
                )
                self._fd = fd
                return
            try:
                if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN):
                    raise
                text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
            finally:
                os.close(fd)
            # the holder may not have written its pid yet
            raise RunFolderBusy(self.run_dir, int(text) if text.isdigit() else None) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._fd = fd

    def release(self) -> None:
        """Let another process run the folder (the file stays)."""
        if self._fd is not None:
            os.close(self._fd)  # closing the only descriptor drops the flock
            self._fd = None
        self._held.pop(self.run_dir.resolve(), None)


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
    """A DataFrame (its index left out) as :func:`atomic_write_table` writes a table."""
    atomic_write_table(path, pa.Table.from_pandas(frame, preserve_index=False))


def atomic_write_table(path: Path, table: pa.Table) -> None:
    """Parquet, zstd-compressed, one chunk per column so the bytes depend only on the data."""
    sink = pa.BufferOutputStream()
    pq.write_table(table.combine_chunks(), sink, compression="zstd")
    atomic_write_bytes(path, sink.getvalue().to_pybytes())


def arrow_table(columns: dict[str, Sequence[Any]], schema: pa.Schema) -> pa.Table:
    """A table of plain values, one sequence per field of ``schema``: int64, float64 (a NaN
    stored as null, as ``pa.Table.from_pandas`` stores it) or large_string (pandas's strings).

    Built from Arrow buffers, not with ``pa.array``, which imports pandas (0.3 s) when it is
    installed, to ask whether the values are pandas's: most of a short command's start.
    """
    return pa.Table.from_arrays(
        [_arrow_array(columns[field.name], field.type) for field in schema], schema=schema
    )


def _arrow_array(values: Sequence[Any], type_: pa.DataType) -> pa.Array:
    validity = None
    if type_ == pa.large_string():
        data = [str.encode(value) for value in values]
        offsets = np.cumsum([0, *map(len, data)], dtype=np.int64)
        buffers = [pa.py_buffer(offsets), pa.py_buffer(b"".join(data))]
    elif type_ == pa.int64():
        buffers = [pa.py_buffer(np.ascontiguousarray(values, dtype=np.int64))]
    elif type_ == pa.float64():
        numbers = np.ascontiguousarray(values, dtype=np.float64)
        nan = np.isnan(numbers)
        if nan.any():
            validity = pa.py_buffer(np.packbits(~nan, bitorder="little"))
        buffers = [pa.py_buffer(numbers)]
    else:
        raise TypeError(f"arrow_table: {type_} columns are not supported")
    return pa.Array.from_buffers(type_, len(values), [validity, *buffers])


# A pickle file of the project (the checkpoint) starts with this magic, the payload's length
# (8 bytes, little-endian) and its sha256 (32 bytes): a file cut short or not written by
# hexapod_ga is told apart before a byte of it is unpickled.
PICKLE_MAGIC = b"hexapod_ga pickle 1\n"
_PICKLE_HEADER = len(PICKLE_MAGIC) + 8 + 32


def atomic_write_pickle(path: Path, obj: Any) -> None:
    """Pickle ``obj`` to ``path`` atomically, behind a header that lets ``read_pickle`` check it."""
    payload = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    header = PICKLE_MAGIC + len(payload).to_bytes(8, "little") + hashlib.sha256(payload).digest()
    atomic_write_bytes(path, header + payload)


def read_pickle(path: Path) -> Any:
    """What ``atomic_write_pickle`` wrote to ``path``; ``DamagedRunFile`` if it is not intact."""
    data = Path(path).read_bytes()
    if data.startswith(PICKLE_MAGIC):
        if len(data) < _PICKLE_HEADER:
            raise DamagedRunFile(path, f"cut short: {len(data)} bytes, less than its header")
        length = int.from_bytes(data[len(PICKLE_MAGIC) : len(PICKLE_MAGIC) + 8], "little")
        payload = data[_PICKLE_HEADER:]
        if len(payload) != length:
            raise DamagedRunFile(
                path, f"{len(payload)} bytes of data where its header says {length}: cut short"
            )
        if hashlib.sha256(payload).digest() != data[_PICKLE_HEADER - 32 : _PICKLE_HEADER]:
            raise DamagedRunFile(path, "its data do not match its sha256: altered")
    elif data[:1] == b"\x80" and data[-1:] == pickle.STOP:
        payload = data  # a bare pickle, as hexapod_ga wrote checkpoints before the header
    else:
        raise DamagedRunFile(path, "not a file hexapod_ga wrote, or a truncated pickle")
    try:
        return pickle.loads(payload)
    except Exception as exc:  # a bare pickle's only check: whether it loads at all
        raise DamagedRunFile(path, f"cannot be unpickled: {type(exc).__name__}") from None


def read_checkpoint(path: Path) -> dict[str, Any]:
    """A run's checkpoint: ``{"config": ..., "state": RunState}``; ``DamagedRunFile`` if not."""
    saved = read_pickle(path)
    if not (isinstance(saved, dict) and {"config", "state"} <= saved.keys()):
        raise DamagedRunFile(path, "not a checkpoint of hexapod_ga: no config and state in it")
    return saved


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
        """Keep the first ``n_records`` (creating the file if needed), drop anything after.

        Raises:
            DamagedRunFile: the journal is missing, holds fewer records than ``n_records`` (the
                checkpoint's count), or its first ``n_records`` are not evaluations 0 .. n-1.
        """
        if not self.path.exists():
            if n_records:
                raise DamagedRunFile(
                    self.path, f"missing, and {CHECKPOINT} counts {n_records} evaluations in it"
                )
            self.path.touch()
            return
        size = self.path.stat().st_size
        if size < n_records * JOURNAL_DTYPE.itemsize:
            raise DamagedRunFile(
                self.path,
                f"cut short: {size // JOURNAL_DTYPE.itemsize} whole records where {CHECKPOINT} "
                f"counts {n_records}",
            )
        committed = np.fromfile(self.path, dtype=JOURNAL_DTYPE, count=n_records)
        if not np.array_equal(committed["evaluation"], np.arange(n_records)):
            raise DamagedRunFile(
                self.path, f"its records are not the evaluations 0-{n_records - 1} in order"
            )
        # whatever a crash left beyond the checkpoint's count was never committed: drop it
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
    first_evaluation: int,
    generation: int,
    scored_leg: np.ndarray,
    fitness,
    genomes,
    ending,
    end_step,
    reused,
) -> np.ndarray:
    """One batch's journal records; ``ending`` as ``Ending.code`` integers."""
    n = len(fitness)
    rec = np.empty(n, dtype=JOURNAL_DTYPE)
    rec["evaluation"] = np.arange(first_evaluation, first_evaluation + n)
    rec["generation"] = generation
    rec["scored_leg"] = scored_leg
    rec["fitness"] = fitness
    rec["genome"] = np.asarray(genomes).reshape(n, robot.GENOME_SIZE)
    rec["ending"] = ending
    rec["end_step"] = end_step
    rec["reused"] = reused
    return rec


def evaluations_frame(
    records: np.ndarray, strategy: str, ablate: str, seed: int, effective_generation: int
) -> pd.DataFrame:
    """The ``evaluations.parquet`` table from journal records.

    The columns of earlier versions come first, unchanged; then ``ended`` (why the evaluation
    ended: ``hexapod_ga.sim.Ending``), ``end_step`` (window steps simulated) and ``reused``
    (True: the gait is bit-identical to an earlier one of the run, whose fitness it was given
    without a new simulation; it still counts against the budget).
    """
    # imported here: python -m hexapod_ga.robustness imports this module, not pandas (0.3 s)
    import pandas as pd

    from hexapod_ga.sim.base import Ending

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
    names = np.array([ending.value for ending in Ending])
    frame["ended"] = names[records["ending"].astype(np.int64)]
    frame["end_step"] = records["end_step"].astype(np.int64)
    frame["reused"] = records["reused"].astype(bool)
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


# The package's folders whose code does not decide a run's result (it reads finished runs).
NOT_RESULT_CODE = ("report",)


def code_hash() -> str:
    """SHA-256 of the code that decides a run's result: every ``.py`` file of the package (its
    path in the package and its bytes, in path order) but the report's, and the robot's URDF.
    Runs with the same code hash, config and environment lock give the same numbers; joining
    pieces of a sweep (``hexapod_ga.report.pieces``) compares it."""
    package = Path(__file__).resolve().parent
    files = sorted(
        path
        for path in package.rglob("*.py")
        if path.relative_to(package).parts[0] not in NOT_RESULT_CODE
    )
    digest = hashlib.sha256()
    for path in files:
        digest.update(path.relative_to(package).as_posix().encode() + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    digest.update(b"urdf\0" + hashlib.sha256(robot.URDF_PATH.read_bytes()).digest())
    return digest.hexdigest()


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
        "code_sha256": code_hash(),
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
