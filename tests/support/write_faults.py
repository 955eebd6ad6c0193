"""A run folder's writes made to fail, as a full disk or a read-only folder fails them.

The run writes its folder through two writers only (``hexapod_ga.runfolder``): the atomic write
of a whole file (a temporary file, then a rename) and the journal's append. :class:`FailingWrites`
wraps both: it counts the writes, and the ``fail_at``-th one writes half its bytes and raises
``OSError(ENOSPC)``, as a disk that fills midway does. :func:`read_only` makes every opening of a
file for writing, and every new folder, under a folder fail with ``EROFS`` or ``EACCES``, as a
read-only mount or a folder of another user does (the suite runs as root, whom file modes do not
stop).
"""

from __future__ import annotations

import builtins
import errno
import os
from pathlib import Path

import pytest

from hexapod_ga.runfolder import journal

# The faults' campaigns (tests/runfolder/test_write_faults.py, test_kill_campaign.py), counted
# here so that docs/guarantees.md gives their counts from the code that runs them:
# the short run's writes of its folder (its manifest; each of its two generations' journal
# records and checkpoint; its results: evaluations, generations, best gait, and its manifest),
# each made to fail in turn
SHORT_RUN_WRITES = 9
# a folder that cannot be written: these errors, a new folder and a run's half-done one
UNWRITABLE = (errno.EROFS, errno.EACCES)
UNWRITABLE_FOLDERS = ("new", "half")
# the random instants a run is killed at: in the default suite, and the full campaign's count
# (``KILL_INSTANTS=20``)
KILL_INSTANTS = 3
KILL_INSTANTS_FULL = 20


class FailingWrites:
    """The run folder's writes counted; the ``fail_at``-th (1, 2, ...) fails, if given."""

    def __init__(self, fail_at: int | None = None, code: int = errno.ENOSPC) -> None:
        self.fail_at, self.code, self.writes, self.failed = fail_at, code, 0, False

    def install(self, monkeypatch: pytest.MonkeyPatch) -> FailingWrites:
        fdopen = os.fdopen

        def wrapped_fdopen(fd, mode="r", *args, **kwargs):
            f = fdopen(fd, mode, *args, **kwargs)
            return _File(f, self) if "w" in mode else f

        def journal_open(path, mode="r", *args, **kwargs):
            f = builtins.open(path, mode, *args, **kwargs)  # noqa: SIM115 (closed by _File)
            return _File(f, self) if "a" in mode else f

        monkeypatch.setattr(os, "fdopen", wrapped_fdopen)
        monkeypatch.setattr(journal, "open", journal_open, raising=False)
        return self

    def write(self, f, data: bytes) -> int:
        self.writes += 1
        if self.writes != self.fail_at:
            return f.write(data)
        self.failed = True
        f.write(bytes(data)[: len(data) // 2])  # what fitted on the disk
        f.flush()
        raise OSError(self.code, os.strerror(self.code))


class _File:
    """A file whose writes go through :meth:`FailingWrites.write`."""

    def __init__(self, f, writes: FailingWrites) -> None:
        self._f, self._writes = f, writes

    def write(self, data: bytes) -> int:
        return self._writes.write(self._f, data)

    def __getattr__(self, name: str):
        return getattr(self._f, name)

    def __enter__(self) -> _File:
        return self

    def __exit__(self, *exc) -> None:
        self._f.close()


WRITE_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_APPEND | os.O_TRUNC


def read_only(monkeypatch: pytest.MonkeyPatch, folder: Path, code: int = errno.EROFS) -> None:
    """Every opening for writing and every new folder under ``folder`` fails with ``code``."""
    folder = Path(folder).resolve()
    real_open, real_mkdir = os.open, os.mkdir

    def under(path) -> bool:
        path = Path(os.fsdecode(path)).resolve()
        return path == folder or folder in path.parents

    def guarded_open(path, flags, *args, **kwargs):
        if flags & WRITE_FLAGS and under(path):
            raise OSError(code, os.strerror(code), os.fsdecode(path))
        return real_open(path, flags, *args, **kwargs)

    def guarded_mkdir(path, *args, **kwargs):
        if under(path):
            raise OSError(code, os.strerror(code), os.fsdecode(path))
        return real_mkdir(path, *args, **kwargs)

    def guarded_builtin_open(file, mode="r", *args, **kwargs):
        if isinstance(file, str | bytes | os.PathLike) and set(mode) & set("wax+") and under(file):
            raise OSError(code, os.strerror(code), os.fsdecode(file))
        return builtin_open(file, mode, *args, **kwargs)

    builtin_open = builtins.open
    monkeypatch.setattr(os, "open", guarded_open)
    monkeypatch.setattr(os, "mkdir", guarded_mkdir)
    monkeypatch.setattr(builtins, "open", guarded_builtin_open)
