"""A run killed without warning (SIGKILL) at random instants, each followed by the same command:
it ends with the bytes of the run that was never killed.

A short smoke run (three generations) in a subprocess is killed at each of :data:`INSTANTS`
instants drawn (seeded) between its start and the uninterrupted run's end: while Python imports,
while Hydra writes its record, between and during the journal's appends, the checkpoints and the
results; then the same command runs to the end. Its ``evaluations.parquet`` and ``best.json``
are byte for byte the uninterrupted run's, its ``generations.parquet`` too but for its clocks,
and no temporary file is left. The default suite tries ``support.write_faults.KILL_INSTANTS``
instants; the full campaign (``KILL_INSTANTS_FULL``) is one command:
``KILL_INSTANTS=20 .venv/bin/pytest -m slow tests/runfolder/test_kill_campaign.py``.
"""

from __future__ import annotations

import contextlib
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from support.write_faults import KILL_INSTANTS

from hexapod_ga.runfolder import layout

pytestmark = [pytest.mark.slow, pytest.mark.sim]  # real runs, in subprocesses

RUN = ("progress=false", "scale=smoke", "sim.window=0.064", "budget=150", "seed=5")
INSTANTS = int(os.environ.get("KILL_INSTANTS", KILL_INSTANTS))
SEED = 20_261_224  # the instants' draw


def command(folder: Path) -> list[str]:
    return [sys.executable, "-m", "hexapod_ga", *RUN, f"out={folder}"]


def results(folder: Path) -> dict[str, object]:
    """The run's results: its files' bytes, generations.parquet without its clocks."""
    held: dict[str, object] = {
        name: (folder / name).read_bytes() for name in (layout.EVALUATIONS, layout.BEST)
    }
    generations = pd.read_parquet(folder / layout.GENERATIONS)
    held[layout.GENERATIONS] = generations.drop(columns=list(layout.CLOCK_COLUMNS))
    return held


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> tuple[dict[str, object], float]:
    """The uninterrupted run's results, and its time from start to end (seconds)."""
    folder = tmp_path_factory.mktemp("whole") / "run"
    start = time.monotonic()
    subprocess.run(command(folder), check=True, capture_output=True, timeout=600)
    return results(folder), time.monotonic() - start


def instants(duration: float) -> list[float]:
    """:data:`INSTANTS` instants in the first 80 % of ``duration`` (a run is not always as fast
    as the reference: each instant must find it still running), drawn with :data:`SEED`."""
    draw = random.Random(SEED)
    return sorted(draw.uniform(0.0, 0.8 * duration) for _ in range(INSTANTS))


@pytest.mark.parametrize("case", range(INSTANTS))
def test_a_run_killed_at_a_random_instant_resumes_to_the_same_bytes(reference, tmp_path, case):
    held, duration = reference
    at = instants(duration)[case]
    folder = tmp_path / "run"
    proc = subprocess.Popen(
        command(folder), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp_path
    )
    with contextlib.suppress(subprocess.TimeoutExpired):
        proc.wait(timeout=at)
    assert proc.returncode is None, f"the run ended before {at:.2f} s: no kill to resume from"
    os.kill(proc.pid, signal.SIGKILL)
    assert proc.wait() == -signal.SIGKILL
    again = subprocess.run(
        command(folder), capture_output=True, text=True, timeout=600, cwd=tmp_path
    )
    assert again.returncode == 0, (at, again.stderr[-2000:])
    got = results(folder)
    for name, value in got.items():
        if isinstance(value, pd.DataFrame):
            pd.testing.assert_frame_equal(value, held[name])
        else:
            assert value == held[name], (at, name)
    assert not list(folder.glob(".*.tmp")), "an atomic write left its temporary file"
    assert not (folder / layout.CHECKPOINT).exists() and not (folder / layout.JOURNAL).exists()
