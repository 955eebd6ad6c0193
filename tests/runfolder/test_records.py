"""The run folder's writer (hexapod_ga.runfolder): atomic writes, the journal, the folder lock,
tables built without pandas."""

from __future__ import annotations

import errno
import math
import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from hexapod_ga.runfolder import atomic, layout, lock
from hexapod_ga.runfolder.journal import Journal, journal_dtype
from hexapod_ga.runfolder.lock import RunFolderLock


def journal_with(path, n: int) -> Journal:
    journal = Journal(path)
    journal.truncate(0)
    rows = np.zeros(n, dtype=journal_dtype())  # only the evaluation numbers matter here
    rows["evaluation"] = np.arange(n)
    rows["fitness"] = np.arange(n) * 0.5
    journal.append(rows)
    return journal


def test_a_journal_longer_than_the_checkpoint_is_cut_to_its_count(tmp_path):
    journal = journal_with(tmp_path / layout.JOURNAL, 10)
    with open(journal.path, "ab") as f:
        f.write(b"torn")  # a crash in the middle of a record
    journal.truncate(7)
    assert journal.read()["evaluation"].tolist() == list(range(7))


def test_a_journal_shorter_than_the_checkpoint_or_missing_is_damaged(tmp_path):
    journal = journal_with(tmp_path / layout.JOURNAL, 10)
    size = journal.path.stat().st_size
    with pytest.raises(atomic.UnreadableRunFile, match=r"cut short: 10 whole records where"):
        journal.truncate(11)
    assert journal.path.stat().st_size == size  # left as it was, for the user to look at
    journal.remove()
    with pytest.raises(atomic.UnreadableRunFile, match=r"missing, and checkpoint.npz counts 5"):
        journal.truncate(5)


def test_a_journal_whose_records_are_out_of_order_is_damaged(tmp_path):
    journal = journal_with(tmp_path / layout.JOURNAL, 10)
    data = bytearray(journal.path.read_bytes())
    data[: journal_dtype().itemsize] = b"\xff" * journal_dtype().itemsize
    journal.path.write_bytes(bytes(data))
    with pytest.raises(atomic.UnreadableRunFile, match=r"not the evaluations 0-9 in order") as e:
        journal.truncate(10)
    assert str(e.value).endswith("remove it and checkpoint.npz to start the run again")


HOLD = (
    "from hexapod_ga.runfolder.lock import RunFolderLock; RunFolderLock.hold({!r}); print('held')"
)


def hold_in_another_process(folder) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", HOLD.format(str(folder))], capture_output=True, text=True
    )


def test_a_folder_is_held_by_one_process_until_it_lets_go(tmp_path):
    folder = tmp_path / "run"
    lock = RunFolderLock.hold(folder)
    try:
        assert RunFolderLock.hold(folder) is lock  # again in this process: a no-op
        assert (folder / layout.LOCK).read_text() == f"{os.getpid()}\n"
        other = hold_in_another_process(folder)
        assert other.returncode != 0
        assert f"RunFolderBusy: {folder} is being run by another process (pid {os.getpid()})" in (
            other.stderr
        )
    finally:
        lock.release()
    assert hold_in_another_process(folder).stdout == "held\n"


def test_a_file_system_without_locks_runs_unguarded_and_says_so(tmp_path, monkeypatch, caplog):
    # Lustre mounted without flock answers ENOSYS: refusing would stop every run on it
    def no_flock(fd, operation):
        raise OSError(errno.ENOSYS, "Function not implemented")

    monkeypatch.setattr(lock.fcntl, "flock", no_flock)
    held = RunFolderLock.hold(tmp_path / "run")
    try:
        assert "not guarding against a second process" in caplog.text
    finally:
        held.release()


# -- tables built without pandas ------------------------------------------------------------
SCHEMA = pa.schema([("name", pa.large_string()), ("seed", pa.int64()), ("value", pa.float64())])


@pytest.mark.parametrize(
    "columns",
    [
        {"name": ["a", "", "ünï ☃"], "seed": [0, -3, 2**40], "value": [1.5, math.nan, -0.0]},
        {"name": ["x", "y"], "seed": [1, 2], "value": [math.nan, math.nan]},
        {"name": [], "seed": [], "value": []},
    ],
    ids=["mixed", "all-nan", "empty"],
)
def test_a_table_without_pandas_is_the_one_pandas_makes(tmp_path, columns):
    """Types, values and nulls (a NaN float is null, as ``pa.Table.from_pandas`` makes it) as
    pandas's table, and pandas reads back the same frame from either file."""
    table = atomic.arrow_table(columns, SCHEMA)
    table.validate(full=True)
    frame = pd.DataFrame(columns).astype({"name": "str", "seed": "int64", "value": "float64"})
    by_pandas = pa.Table.from_pandas(frame, schema=SCHEMA, preserve_index=False)
    assert table.equals(by_pandas)
    assert table["value"].null_count == by_pandas["value"].null_count
    atomic.atomic_write_table(tmp_path / "ours.parquet", table)
    atomic.atomic_write_parquet(tmp_path / "pandas.parquet", frame)
    ours, theirs = (pd.read_parquet(tmp_path / f"{name}.parquet") for name in ("ours", "pandas"))
    assert list(ours.dtypes) == list(theirs.dtypes) and ours.equals(theirs)
    assert pq.read_table(tmp_path / "ours.parquet").equals(by_pandas)


def test_a_table_without_pandas_takes_only_the_types_it_knows():
    with pytest.raises(TypeError, match="int32"):
        atomic.arrow_table({"n": [1]}, pa.schema([("n", pa.int32())]))
