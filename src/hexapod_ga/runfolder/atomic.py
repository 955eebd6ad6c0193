"""Atomic writes of a run folder's files, and ``UnreadableRunFile``.

Every file is written atomically (a temporary file in the same folder, flushed, fsynced, then
renamed over the target), so a crash never leaves a half file. A file broken from outside (cut
short, overwritten, not what hexapod_ga wrote) raises ``UnreadableRunFile``, which names the file,
what is wrong and what to do, before anything is read from it into the run; the checks of what
each file may hold are ``hexapod_ga.runfolder.contents``'s and ``.tables``'s.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from hexapod_ga.config.usage import UsageError
from hexapod_ga.runfolder.layout import CHECKPOINT, JOURNAL, MANIFEST

if TYPE_CHECKING:
    import pandas as pd

_UMASK = os.umask(0)
os.umask(_UMASK)

# What to do about a broken file of a run in progress: the checkpoint and the journal go together
_START_AGAIN = "remove it and {other} to start the run again"
REMEDIES = {
    CHECKPOINT: _START_AGAIN.format(other=JOURNAL) + ", or restore it from a backup",
    JOURNAL: _START_AGAIN.format(other=CHECKPOINT),
    MANIFEST: "restore it from a backup, or remove the run folder and run the run again",
}


class UnreadableRunFile(ValueError):
    """A file of a run folder that is cut short or is not what hexapod_ga wrote.

    Args:
        path: the file.
        problem: what is wrong with it, e.g. ``"cut short: 1200 of 2400 bytes"``.
        remedy: what the user can do, e.g. ``"remove it and ... to start the run again"``.
    """

    def __init__(self, path: Path, problem: str, remedy: str | None = None) -> None:
        self.path, self.problem = Path(path), problem
        self.remedy = remedy or REMEDIES.get(self.path.name, "restore it from a backup")
        super().__init__(f"{path} is unreadable ({problem}); {self.remedy}")

    def as_usage(self, key: str = "RUN_DIR") -> UsageError:
        """The command's one line for it: ``KEY=<run folder> is not allowed: <this>``."""
        return UsageError(key, self.path.parent, str(self))


# The errors of a write that the disk or the folder causes, not the run: the disk full (or the
# user's quota), the file system read-only, the folder not writable
UNWRITABLE = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM})


class RunFolderUnwritable(UsageError):
    """A file of a run folder that could not be written (:data:`UNWRITABLE`). Nothing
    half-written stays: an atomic write's temporary file is removed, and a journal record torn
    by the failed write is past the checkpoint's count, dropped when the run resumes.

    Args:
        path: the file.
        error: the write's ``OSError``.
    """

    def __init__(self, path: Path, error: OSError) -> None:
        self.path, self.error = Path(path), error
        super().__init__(
            "out",
            self.path.parent,
            f"a folder that can be written ({self.path.name}: {error.strerror or error}); "
            "once it can, the same command resumes the run from its last checkpoint",
        )


@contextlib.contextmanager
def writing(path: Path):
    """``RunFolderUnwritable`` for a write of ``path`` that fails with an :data:`UNWRITABLE`."""
    try:
        yield
    except OSError as exc:
        if exc.errno not in UNWRITABLE:
            raise
        raise RunFolderUnwritable(path, exc) from None


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never half.

    Raises:
        RunFolderUnwritable: the disk is full, or the folder cannot be written.
    """
    path = Path(path)
    with writing(path):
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


def check_writable(folder: Path) -> None:
    """Raise OSError unless ``folder`` exists or can be made, and a file can be written in it."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".write-test.", dir=folder)
    os.close(fd)
    os.unlink(tmp)


# The checked reads live in hexapod_ga.runfolder.contents and .tables (what each file may
# hold); these are their names of old, for the files no door holds to a shape or table of its own.
def read_parquet(path: Path, columns: list[str] | None = None) -> pd.DataFrame:
    """A Parquet table of a run folder (its ``columns``, or all); ``UnreadableRunFile`` if it is not
    one (``tables.read_table``: a link or a folder, cut short, overwritten, without those
    columns)."""
    from hexapod_ga.runfolder import tables

    return tables.read_table(path, tables.Table({}), columns)


def parquet_rows(path: Path) -> int:
    """The number of rows of a run folder's Parquet table, from its footer; ``UnreadableRunFile`` if
    it is not one."""
    from hexapod_ga.runfolder import tables

    return tables.parquet_rows(path)


def read_json(path: Path) -> Any:
    """A JSON file of a run folder or a summary; ``UnreadableRunFile`` if it is not the JSON
    hexapod_ga writes (``contents.read_json``: a link or a folder, cut short, overwritten, not
    text, NaN or a number past its range)."""
    from hexapod_ga.runfolder import contents

    return contents.read_json(path)
