"""Whether a process holds a run folder's lock, as the kernel sees it; the lock never taken.

A run holds an exclusive ``flock`` on the folder's ``.lock`` for its lifetime
(``hexapod_ga.runfolder.lock``); the pid written in the file outlives its process, so it says
who ran the folder last, not whether anyone runs it now. The kernel's own table says that:

- on a local file system, ``/proc/locks`` lists every ``flock`` with its holder's pid and the
  locked file's device and inode, matched here against ``os.stat`` of ``.lock``;
- on a network file system the lock may be another host's, which no local table lists: the
  NFS client turns a ``flock`` into a whole-file POSIX lock on the server, which
  ``fcntl(F_GETLK)`` on the file opened read-only asks about (a query: it takes nothing). A
  file system that cannot answer (no lock manager, Lustre without ``-o flock``) is "unknown".

Nothing here writes, creates or locks a file: reading ``/proc/locks`` and opening ``.lock``
read-only for one query is all.
"""

from __future__ import annotations

import errno
import fcntl
import os
import struct
from dataclasses import dataclass
from pathlib import Path

PROC_LOCKS = Path("/proc/locks")
PROC_MOUNTS = Path("/proc/self/mounts")
# File systems whose locks another host may hold (the local kernel's table cannot tell)
NETWORK_FILE_SYSTEMS = frozenset(
    {"nfs", "nfs4", "cifs", "smb3", "smbfs", "lustre", "gpfs", "beegfs", "ceph", "glusterfs"}
)
_FLOCK = "hhqqi"  # struct flock on Linux x86-64 and arm64: type, whence, start, len, pid


@dataclass(frozen=True)
class Holder:
    """Who holds a lock file: ``held`` True (``pid`` the holder's, None where the kernel does
    not say: another host's), False (nobody), or None (cannot tell: ``reason`` says why)."""

    held: bool | None
    pid: int | None = None
    reason: str = ""


class LockTable:
    """The kernel's table of ``flock`` locks, read once for a whole catalog.

    Args:
        proc_locks: the table (``/proc/locks``); missing (not Linux): only a network file
            system's locks are answered (by ``F_GETLK``), the others are unknown.
        mounts: the mount table, for each folder's file system type.
    """

    def __init__(self, proc_locks: Path = PROC_LOCKS, mounts: Path = PROC_MOUNTS) -> None:
        self.flocks = _read_flocks(proc_locks)
        self.mounts = _read_mounts(mounts)
        self._network: dict[int, bool] = {}  # by device: whether its file system is one

    def holder(self, lock_file: Path) -> Holder:
        """Who holds ``lock_file`` (a run folder's ``.lock``) now."""
        try:
            stat = os.stat(lock_file)
        except FileNotFoundError:
            return Holder(False)
        key = (os.major(stat.st_dev), os.minor(stat.st_dev), stat.st_ino)
        if self.flocks is not None and key in self.flocks:
            return Holder(True, self.flocks[key])
        if stat.st_dev not in self._network:
            self._network[stat.st_dev] = self.file_system(lock_file) in NETWORK_FILE_SYSTEMS
        if self._network[stat.st_dev]:
            return posix_holder(lock_file)
        if self.flocks is None:
            return Holder(None, reason=f"no {PROC_LOCKS} to read")
        return Holder(False)

    def file_system(self, path: Path) -> str:
        """The type of the file system ``path`` is on (``ext4``, ``nfs4``), "" if unknown."""
        path = os.path.realpath(path)
        best, kind = "", ""
        for mount_point, fs_type in self.mounts:
            inside = path == mount_point or path.startswith(mount_point.rstrip("/") + "/")
            if inside and len(mount_point) >= len(best):
                best, kind = mount_point, fs_type
        return kind


def posix_holder(lock_file: Path) -> Holder:
    """``F_GETLK`` on ``lock_file`` opened read-only: the lock a write lock would meet, if any."""
    try:
        fd = os.open(lock_file, os.O_RDONLY | os.O_CLOEXEC)
    except OSError as exc:
        return Holder(None, reason=f"cannot open {lock_file.name}: {exc.strerror}")
    try:
        query = struct.pack(_FLOCK, fcntl.F_WRLCK, os.SEEK_SET, 0, 0, 0)
        answer = fcntl.fcntl(fd, fcntl.F_GETLK, query)
    except OSError as exc:
        unsupported = exc.errno in (errno.ENOLCK, errno.ENOSYS, errno.EOPNOTSUPP, errno.EINVAL)
        why = "its file system cannot say who locks it" if unsupported else exc.strerror
        return Holder(None, reason=why)
    finally:
        os.close(fd)
    kind, _, _, _, pid = struct.unpack(_FLOCK, answer)
    if kind == fcntl.F_UNLCK:
        return Holder(False)
    # a pid of 0 or of no local process: the holder is on another host
    return Holder(True, pid if pid > 0 and _alive(pid) else None)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _read_flocks(path: Path) -> dict[tuple[int, int, int], int] | None:
    """``/proc/locks``' FLOCK lines as ``{(major, minor, inode): pid}``; None if unreadable.

    A line: ``1: FLOCK  ADVISORY  WRITE 13158 fe:00:2148672 0 EOF`` (device in hex, inode in
    decimal); a waiting request (``->``) holds nothing.
    """
    try:
        text = path.read_text()
    except OSError:
        return None
    flocks: dict[tuple[int, int, int], int] = {}
    for line in text.splitlines():
        fields = line.split()
        if len(fields) < 6 or fields[1] != "FLOCK":
            continue
        try:
            major, minor, inode = fields[5].split(":")
            flocks[(int(major, 16), int(minor, 16), int(inode))] = int(fields[4])
        except ValueError:
            continue
    return flocks


def _read_mounts(path: Path) -> list[tuple[str, str]]:
    """(mount point, file system type) of every mount; none if the table is unreadable."""
    try:
        lines = path.read_text().splitlines()
    except OSError:
        return []
    mounts = []
    for line in lines:
        fields = line.split()
        if len(fields) >= 3:
            # the kernel writes a space in a mount point as \040
            mounts.append((fields[1].replace("\\040", " "), fields[2]))
    return mounts
