"""A temporary file of an atomic write that a kill left before its rename: the run's own are
removed once a run holds the folder's lock (no process of it is alive then); the replay's, which
writes without the lock, are left alone."""

from __future__ import annotations

from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.lock import RunFolderLock


def test_the_runs_own_temporary_files_are_removed_once_its_lock_is_held(tmp_path):
    folder = tmp_path / "run"
    folder.mkdir()
    own = [folder / f".{name}.k9x2ab.tmp" for name in (layout.MANIFEST, layout.CHECKPOINT)]
    others = [folder / f".{layout.GAIT_PARQUET}.k9x2ab.tmp", folder / "notes.tmp"]
    for path in own + others:
        path.write_bytes(b"half")
    lock = RunFolderLock.hold(folder)
    try:
        assert not any(path.exists() for path in own)
        assert all(path.exists() for path in others)
        assert (folder / layout.MANIFEST).exists() is False  # nothing else written
    finally:
        lock.release()
