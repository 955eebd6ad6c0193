"""One process per run folder: an exclusive ``flock`` on the folder's ``.lock``."""

from __future__ import annotations

import contextlib
import errno
import fcntl
import glob
import logging
import os
from pathlib import Path

from hexapod_ga.runfolder.contents import check_file
from hexapod_ga.runfolder.layout import CHECKPOINT, LOCK, MANIFEST, RUN_FILES

log = logging.getLogger("hexapod_ga")


class RunFolderBusy(RuntimeError):
    """Another live process holds the run folder's lock."""

    def __init__(self, run_dir: Path, pid: int | None) -> None:
        self.run_dir, self.pid = Path(run_dir), pid
        holder = f"pid {pid}" if pid is not None else "pid unknown"
        super().__init__(
            f"{run_dir} is being run by another process ({holder}); "
            "wait for it or choose another out="
        )


_NO_LOCKS = {errno.ENOLCK, errno.ENOSYS, errno.EOPNOTSUPP}
# The files the run writes atomically (``hexapod_ga.runfolder.atomic``: ``.NAME.XXXX.tmp``, then
# a rename): a temporary file of one of them is the run's own, left by a kill before its rename
# if no process holds the lock, and removed once the lock is held
RUN_WRITTEN = (MANIFEST, CHECKPOINT, *RUN_FILES.values())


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
        """Lock ``run_dir`` (made if missing) for this process, or raise ``RunFolderBusy``
        (``UnreadableRunFile`` if ``.lock`` is a link or a folder)."""
        key = Path(run_dir).resolve()
        if key not in cls._held:
            lock = cls(run_dir)
            lock._acquire()
            cls._held[key] = lock
        return cls._held[key]

    def _acquire(self) -> None:
        self.run_dir.mkdir(parents=True, exist_ok=True)
        check_file(self.path, "remove it: the run writes this file itself")
        # never through a link, even one made since the check: a lock's pid is written into it
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC | os.O_NOFOLLOW, 0o666)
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
        self._remove_left_writes()

    def _remove_left_writes(self) -> None:
        """Remove the temporary files of :data:`RUN_WRITTEN` that a killed run left."""
        for name in RUN_WRITTEN:
            for left in self.run_dir.glob(f".{glob.escape(name)}.*.tmp"):
                if left.is_file() and not left.is_symlink():
                    with contextlib.suppress(OSError):  # a folder that cannot be written
                        left.unlink()
                        log.info(
                            "%s: removed %s, left by a run that was killed", self.run_dir, left.name
                        )

    def release(self) -> None:
        """Let another process run the folder (the file stays)."""
        if self._fd is not None:
            os.close(self._fd)  # closing the only descriptor drops the flock
            self._fd = None
        self._held.pop(self.run_dir.resolve(), None)
