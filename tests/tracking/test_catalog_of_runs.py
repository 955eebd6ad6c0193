"""The catalog of real runs: a run going on is "running" with its pid, a killed one "stopped at
k of n" at its checkpoint, a resumed one finished, a cut manifest "unreadable"; the catalog
changes no byte of a folder, and a run that starts while the catalog reads is not refused."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import threading

import pandas as pd
import pytest
from support.catalog_folders import wait_for
from support.commands import evolve, start
from support.run_folders import cut_manifest, files_and_hashes

from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.checkpoint import read_checkpoint
from hexapod_ga.runfolder.journal import journal_dtype
from hexapod_ga.tracking import listing
from hexapod_ga.tracking.catalog import State, read_run_folder
from hexapod_ga.tracking.lock_view import LockTable

pytestmark = [pytest.mark.slow, pytest.mark.sim]
# 30 generations of 50 gaits of 2 control steps: long enough to be caught running
RUN = ("strategy=decentralized", "scale=smoke", "sim.window=0.064", "seed=0")
FOLDER = "data/runs/pybullet/paper/smoke/decentralized/ablate-none/seed-0"


def runs_command(root, *args) -> list[dict]:
    out = subprocess.run(
        [sys.executable, "-m", "hexapod_ga", "runs", str(root), "--format", "json", *args],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return json.loads(out.stdout)


def test_a_run_is_running_then_stopped_at_its_checkpoint_then_finished(tmp_path):
    folder = tmp_path / FOLDER
    journal = folder / layout.JOURNAL
    proc = start(*RUN, cwd=tmp_path)
    wait_for(lambda: journal.exists() and journal.stat().st_size >= 200 * journal_dtype().itemsize)
    (entry,) = runs_command(tmp_path / "data/runs")
    assert entry["status"] == f"running (pid {proc.pid})" and entry["state"] == "running"
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate()
    committed = read_checkpoint(folder / layout.CHECKPOINT).run["evaluations"]
    assert committed >= 150 and committed % 50 == 0
    (entry,) = runs_command(tmp_path / "data/runs")
    assert entry["status"] == f"stopped at {committed} of 1500"
    # the catalog reads, changing nothing; a run resumed meanwhile is not refused
    before = files_and_hashes(folder)
    for _ in range(3):
        listing.catalog(tmp_path / "data/runs")
    assert files_and_hashes(folder) == before
    reads, stop = [], threading.Event()

    def read_on() -> None:
        while not stop.is_set():
            reads.append(read_run_folder(folder, LockTable()).state)

    reader = threading.Thread(target=read_on)
    reader.start()
    try:
        resumed = evolve(*RUN, cwd=tmp_path, check=False)
    finally:
        stop.set()
        reader.join()
    assert resumed.returncode == 0, resumed.stderr
    assert "resuming from checkpoint" in resumed.stdout + resumed.stderr
    assert len(reads) > 10 and State.running in reads
    (entry,) = runs_command(tmp_path / "data/runs")
    last = pd.read_parquet(folder / layout.GENERATIONS).iloc[-1]
    assert entry["status"] == "finished"
    assert entry["evaluations"] == last["evaluations"] == 1500
    assert (entry["cpu_time"], entry["wall_time"]) == (last["cpu_time"], last["wall_time"])
    assert entry["best_fitness"] == json.loads((folder / layout.BEST).read_text())["fitness"]
    # a copy of it with its manifest cut short
    cut = tmp_path / FOLDER.replace("seed-0", "seed-1")
    shutil.copytree(folder, cut)
    cut_manifest(cut)
    states = {row["path"]: row["status"] for row in runs_command(tmp_path / "data/runs")}
    assert states[str(cut)] == "unreadable: manifest.json"
    assert states[str(folder)] == "finished"
    stopped = runs_command(tmp_path / "data/runs", "--state", "unreadable", "--where", "seed=1")
    assert [row["path"] for row in stopped] == [str(cut)]
