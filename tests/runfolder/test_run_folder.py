"""A run folder's ownership and its damaged files, with real runs of ``python -m hexapod_ga``.

One process per folder (an OS lock on ``.lock`` that the kernel drops when the process dies), and
a checkpoint or journal damaged from outside: one line naming the file and what to do, exit 2,
nothing written; never a traceback, never a silently different result.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from support.commands import error_lines, evolve, start
from support.harm import harmful_pickle

from hexapod_ga.runfolder import journal, layout

pytestmark = [pytest.mark.slow, pytest.mark.sim]
# 6 centralized generations of 50 smoke evaluations: a few seconds
RUN = ("scale=smoke", "budget=300", "strategy=centralized")


@pytest.fixture(scope="module")
def alone(tmp_path_factory) -> bytes:
    """``evaluations.parquet`` of the run made alone, uninterrupted."""
    cwd = tmp_path_factory.mktemp("alone")
    evolve(*RUN, "out=alone", cwd=cwd)
    return (cwd / "alone" / layout.EVALUATIONS).read_bytes()


def killed_after_checkpoint(cwd: Path, out: str) -> Path:
    """A run killed without warning (SIGKILL) once its first checkpoint is written."""
    proc = start(*RUN, f"out={out}", cwd=cwd)
    checkpoint = cwd / out / layout.CHECKPOINT
    deadline = time.monotonic() + 120
    while not checkpoint.exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate()
    assert checkpoint.exists() and not (cwd / out / layout.EVALUATIONS).exists()
    return cwd / out


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file of the run folder but Hydra's log, which Hydra appends to before the run
    starts, and the lock file, where each holder writes its pid."""
    skip = ("evolve.log", layout.LOCK)
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file() and p.name not in skip}


# -- one process per run folder ---------------------------------------------------------------
def test_two_runs_on_one_folder_one_runs_the_other_exits_2_naming_the_folder_and_pid(
    tmp_path, alone
):
    first, second = (start(*RUN, "out=shared", cwd=tmp_path) for _ in range(2))
    results = {}
    for proc in (first, second):
        stdout, stderr = proc.communicate(timeout=600)
        results[proc.pid] = (proc.returncode, stdout, stderr)
    codes = sorted(code for code, _, _ in results.values())
    assert codes == [0, 2], results
    (winner,) = (pid for pid, (code, _, _) in results.items() if code == 0)
    (_, stdout, stderr) = next(r for r in results.values() if r[0] == 2)
    lines = error_lines(stderr)
    assert lines == [
        "hexapod_ga: error: out=shared is not allowed: "
        f"shared is being run by another process (pid {winner}); "
        "wait for it or choose another out="
    ]
    assert "Traceback" not in stderr
    assert (tmp_path / "shared" / layout.EVALUATIONS).read_bytes() == alone
    manifest = json.loads((tmp_path / "shared" / layout.MANIFEST).read_text())
    assert manifest["status"] == "complete" and manifest["resumed"] == []
    # the lock file stays, with the last holder's pid; nothing holds it now
    assert (tmp_path / "shared" / layout.LOCK).read_text() == f"{winner}\n"
    # a finished run's lock file blocks neither the replay nor the same command
    replay = subprocess.run(
        [sys.executable, "-m", "hexapod_ga.replay", "shared"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert replay.returncode == 0, replay.stderr
    assert (tmp_path / "shared" / layout.RECORDING).exists()
    again = evolve(*RUN, "out=shared", cwd=tmp_path)
    assert "run already complete" in again.stdout + again.stderr


def test_the_lock_of_a_killed_run_does_not_block_its_resume(tmp_path, alone):
    folder = killed_after_checkpoint(tmp_path, "killed")
    assert (folder / layout.LOCK).read_text().strip().isdigit()  # the dead process's pid
    resumed = evolve(*RUN, "out=killed", cwd=tmp_path)
    assert "resuming from checkpoint" in resumed.stdout + resumed.stderr
    assert (folder / layout.EVALUATIONS).read_bytes() == alone


# -- a damaged checkpoint or journal ----------------------------------------------------------
def cut_in_half(path: Path) -> None:
    os.truncate(path, path.stat().st_size // 2)


def garbage(path: Path) -> None:
    path.write_bytes(bytes(range(256)) * 8)


def journal_cut_short(path: Path) -> None:
    os.truncate(path, 10 * journal.journal_dtype().itemsize + 7)  # 10 whole records and a piece


@pytest.mark.parametrize(
    ("damage", "name", "problem", "remedy"),
    [
        (cut_in_half, layout.CHECKPOINT, "not a checkpoint hexapod_ga wrote", "remove it and eval"),
        (garbage, layout.CHECKPOINT, "not a checkpoint hexapod_ga wrote", "remove it and eval"),
        (journal_cut_short, layout.JOURNAL, "cut short: 10 whole records", "remove it and check"),
    ],
    ids=["checkpoint-cut-in-half", "checkpoint-garbage", "journal-cut-short"],
)
def test_a_damaged_file_gets_one_line_exit_2_and_nothing_written(
    tmp_path, damage, name, problem, remedy
):
    folder = killed_after_checkpoint(tmp_path, "run")
    damage(folder / name)
    before = snapshot(folder)
    out = evolve(*RUN, "out=run", cwd=tmp_path, check=False)
    assert out.returncode == 2, out.stderr
    lines = error_lines(out.stderr)
    assert len(lines) == 1, out.stderr
    assert lines[0].startswith(
        f"hexapod_ga: error: out=run is not allowed: run/{name} is unreadable ("
    )
    assert problem in lines[0] and remedy in lines[0]
    assert "Traceback" not in out.stderr
    assert snapshot(folder) == before  # no manifest update, no journal truncation, no outputs


def test_a_checkpoint_of_the_pickle_format_is_named_never_loaded_exit_2(tmp_path):
    """A folder of a version that pickled its checkpoint, the pickle made to run a command when
    it is loaded: the command names the file and what to do, and nothing runs."""
    folder = killed_after_checkpoint(tmp_path, "old")
    marker = tmp_path / "ran"
    (folder / layout.CHECKPOINT).unlink()
    (folder / layout.OLD_CHECKPOINT).write_bytes(harmful_pickle(marker))
    before = snapshot(folder)
    out = evolve(*RUN, "out=old", cwd=tmp_path, check=False)
    assert out.returncode == 2
    assert error_lines(out.stderr) == [
        f"hexapod_ga: error: out=old is not allowed: {Path('old') / layout.OLD_CHECKPOINT} is "
        "unreadable (a checkpoint of a version before 0.2, a pickle, which this version never "
        "loads); finish the run with the version that made it (its manifest's git.commit), or "
        f"remove {layout.OLD_CHECKPOINT} and {layout.JOURNAL} to start the run again"
    ]
    assert not marker.exists()
    assert snapshot(folder) == before
