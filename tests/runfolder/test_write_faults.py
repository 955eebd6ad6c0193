"""Faults while a run writes its folder: the disk full at each of its writes, a folder that
cannot be written.

A short smoke run (two generations) writes its folder :data:`WRITES` times (the atomic writes of
its manifest, checkpoints and results, and the journal's appends). For each k, the k-th write
fails as a full disk fails it (``support.write_faults``: half its bytes written, then
``ENOSPC``): the run command stops with one line and exit code 2, no file of the folder is half
written (no temporary file left, every file there reads), and the same command, once the disk
has room, ends the run with the bytes of the run that always had room. A folder whose writes
fail with ``EROFS`` or ``EACCES`` (a read-only mount, another user's folder: the suite runs as
root, whom file modes do not stop): one line, exit code 2, not a byte of it changed.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pandas as pd
import pytest
from support.run_folders import files_and_hashes
from support.write_faults import (
    SHORT_RUN_WRITES,
    UNWRITABLE,
    UNWRITABLE_FOLDERS,
    FailingWrites,
    read_only,
)

from hexapod_ga.runfolder import layout

pytestmark = pytest.mark.sim  # real runs, in-process

RUN = ("progress=false", "scale=smoke", "sim.window=0.064", "budget=100", "seed=3")
WRITES = SHORT_RUN_WRITES  # (support.write_faults says which)
RESULTS = (layout.EVALUATIONS, layout.BEST)


def run_command(folder: Path, monkeypatch) -> None:
    """``python -m hexapod_ga RUN out=folder``, in-process (its exit as ``SystemExit``)."""
    from hexapod_ga.evolve import command

    monkeypatch.setattr(sys, "argv", ["hexapod_ga", *RUN, f"out={folder}"])
    command.main()


def results(folder: Path) -> dict[str, object]:
    """What the run's results hold: its files' bytes, generations.parquet without its clocks."""
    held: dict[str, object] = {name: (folder / name).read_bytes() for name in RESULTS}
    generations = pd.read_parquet(folder / layout.GENERATIONS)
    held[layout.GENERATIONS] = generations.drop(columns=list(layout.CLOCK_COLUMNS))
    return held


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> dict[str, object]:
    """The run with room for every write, and its number of writes."""
    folder = tmp_path_factory.mktemp("room") / "run"
    with pytest.MonkeyPatch.context() as monkeypatch:
        writes = FailingWrites().install(monkeypatch)
        run_command(folder, monkeypatch)
    return {"writes": writes.writes, **results(folder)}


def test_the_short_run_writes_its_folder_this_many_times(reference):
    assert reference["writes"] == WRITES


def _same(held: dict[str, object], reference: dict[str, object]) -> None:
    for name, value in held.items():
        if isinstance(value, pd.DataFrame):
            pd.testing.assert_frame_equal(value, reference[name])
        else:
            assert value == reference[name], name


@pytest.mark.parametrize("k", range(1, WRITES + 1))
def test_a_disk_full_at_any_write_stops_the_run_in_one_line_and_it_resumes_the_same(
    reference, tmp_path, monkeypatch, capsys, k
):
    folder = tmp_path / "run"
    with monkeypatch.context() as patched:
        writes = FailingWrites(fail_at=k).install(patched)
        with pytest.raises(SystemExit) as stopped:
            run_command(folder, patched)
    assert writes.failed
    err = capsys.readouterr().err
    assert stopped.value.code == 2, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith(f"hexapod_ga: error: out={folder} is not allowed: "), err
    assert "No space left on device" in lines[0] and "resumes the run" in lines[0], err
    assert not list(folder.glob(".*.tmp")), "an atomic write left its temporary file"
    run_command(folder, monkeypatch)  # room again: the same command
    _same(results(folder), reference)
    assert not (folder / layout.CHECKPOINT).exists() and not (folder / layout.JOURNAL).exists()


@pytest.mark.parametrize("code", UNWRITABLE)
@pytest.mark.parametrize("folder_name", UNWRITABLE_FOLDERS)
def test_a_folder_that_cannot_be_written_is_one_line_and_nothing_changed(
    tmp_path, monkeypatch, capsys, code, folder_name
):
    folder = tmp_path / folder_name
    if folder_name == "half":  # a run stopped by a full disk after its first checkpoint
        with monkeypatch.context() as patched:
            FailingWrites(fail_at=4).install(patched)  # the second journal append
            with pytest.raises(SystemExit):
                run_command(folder, patched)
        assert (folder / layout.CHECKPOINT).exists()
    before = files_and_hashes(tmp_path)
    capsys.readouterr()
    with monkeypatch.context() as patched:
        read_only(patched, tmp_path, code)
        with pytest.raises(SystemExit) as refused:
            run_command(folder, patched)
    err = capsys.readouterr().err
    assert refused.value.code == 2, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"hexapod_ga: error: out={folder}"), err
    assert os.strerror(code) in lines[0], err
    assert files_and_hashes(tmp_path) == before
    assert folder.exists() == (folder_name == "half")
