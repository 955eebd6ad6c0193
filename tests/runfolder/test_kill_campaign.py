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
import shutil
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
    """:data:`INSTANTS` instants in ``[0, duration)``, drawn with :data:`SEED`."""
    draw = random.Random(SEED)
    return sorted(draw.uniform(0.0, duration) for _ in range(INSTANTS))


def killed_at(folder: Path, at: float) -> bool:
    """Start the run and SIGKILL it ``at`` seconds later; False if it ended before."""
    proc = subprocess.Popen(
        command(folder), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=folder.parent
    )
    with contextlib.suppress(subprocess.TimeoutExpired):
        proc.wait(timeout=at)
    if proc.returncode is None:
        os.kill(proc.pid, signal.SIGKILL)
    return proc.wait() == -signal.SIGKILL


@pytest.mark.parametrize("case", range(INSTANTS))
def test_a_run_killed_at_a_random_instant_resumes_to_the_same_bytes(reference, tmp_path, case):
    held, duration = reference
    at = instants(duration)[case]
    folder = tmp_path / "run"
    # a run faster than the reference may end first: the instant, earlier, in a fresh folder
    for attempt in range(3):
        if killed_at(folder, at / 2**attempt):
            break
        shutil.rmtree(folder)
    else:
        pytest.fail(f"the run ended before {at:.2f} s, {at / 2:.2f} s and {at / 4:.2f} s")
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
    # a temporary file a kill left before its rename is removed by the run that resumes
    assert not list(folder.glob(".*.tmp")), "a temporary file of an atomic write is left"
    assert not (folder / layout.CHECKPOINT).exists() and not (folder / layout.JOURNAL).exists()
