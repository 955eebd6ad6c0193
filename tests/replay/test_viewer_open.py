"""``python -m hexapod_ga.replay RUN --open`` where the rerun viewer cannot show (no display, or
a viewer that stops at its start): one line saying so and how to open the recording elsewhere,
exit status 1, the replay's files written."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from support import fabricate

from hexapod_ga.replay import best_gait
from hexapod_ga.runfolder import layout

# a viewer that would leave a mark if it were started
MARK_VIEWER = "import pathlib, sys; pathlib.Path(sys.argv[1]).touch()"


def test_no_display_on_linux_starts_no_viewer_and_says_so(tmp_path):
    mark = tmp_path / "started"
    problem = best_gait.open_viewer(
        tmp_path / "best.rrd",
        environ={"HOME": "/root"},
        platform="linux",
        command=[sys.executable, "-c", MARK_VIEWER, str(mark)],
    )
    assert problem == (
        "no display for the rerun viewer (none of DISPLAY, WAYLAND_DISPLAY, WAYLAND_SOCKET is set)"
    )
    assert not mark.exists()


def test_a_viewer_that_stops_at_its_start_is_said(tmp_path):
    problem = best_gait.open_viewer(
        tmp_path / "best.rrd",
        environ={"DISPLAY": ":99"},
        platform="linux",
        command=[sys.executable, "-c", "import sys; sys.exit(3)"],
    )
    assert problem == "the rerun viewer stopped at its start (exit code 3)"


def test_a_viewer_that_keeps_running_is_open(tmp_path, monkeypatch):
    monkeypatch.setattr(best_gait, "VIEWER_START_SECONDS", 0.1)
    sleeper = [sys.executable, "-c", "import time; time.sleep(1)"]  # ends by itself
    for platform, environ in (("linux", {"WAYLAND_DISPLAY": "wayland-0"}), ("darwin", {})):
        assert best_gait.open_viewer(tmp_path / "x.rrd", environ, platform, sleeper) is None


@pytest.mark.sim
def test_replay_open_without_a_display_is_one_line_and_exit_1(tmp_path):
    """A made-up complete run (its best gait simulated again, unchecked: its fitness is made
    up) replayed with --open where no display is set."""
    run = tmp_path / "run"
    fabricate.fabricate_run(run, "decentralized", "none", 0, scale="smoke")
    env = {k: v for k, v in os.environ.items() if k not in best_gait.DISPLAY_VARIABLES}
    out = subprocess.run(
        [sys.executable, "-m", "hexapod_ga.replay", str(run), "--open", "--no-check"],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert out.returncode == 1, out.stderr
    recording = run / layout.RECORDING
    assert recording.is_file() and f"wrote {recording}" in out.stdout
    assert "opened the rerun viewer" not in out.stdout
    assert out.stderr.splitlines()[-1] == (
        "hexapod_ga.replay: --open: no display for the rerun viewer (none of DISPLAY, "
        "WAYLAND_DISPLAY, WAYLAND_SOCKET is set); the replay is written: open its recording "
        f"with `rerun {recording}` on a machine with a display"
    )
