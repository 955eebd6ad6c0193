"""Running ``python -m hexapod_ga`` as a user does, for the tests."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path


def evolve(*overrides: str, cwd: Path, check: bool = True, **kw) -> subprocess.CompletedProcess:
    out = subprocess.run(
        [sys.executable, "-m", "hexapod_ga", "progress=false", *overrides],
        cwd=cwd,
        capture_output=True,
        text=True,
        **kw,
    )
    if check and out.returncode != 0:
        raise AssertionError(f"exit {out.returncode}\n{out.stdout}\n{out.stderr}")
    return out


def start(*overrides: str, cwd: Path) -> subprocess.Popen:
    """``python -m hexapod_ga`` in the background, its output captured (``communicate()``)."""
    return subprocess.Popen(
        [sys.executable, "-m", "hexapod_ga", "progress=false", *overrides],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def kill_when_journal_holds(proc: subprocess.Popen, journal: Path, size: int) -> None:
    """SIGKILL ``proc`` (no warning) once ``journal`` holds ``size`` bytes, or after 2 min."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if journal.exists() and journal.stat().st_size >= size:
            break
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate()


def error_lines(stderr: str) -> list[str]:
    """stderr without PyBullet's banner (printed when it is imported)."""
    return [line for line in stderr.splitlines() if "pybullet build time" not in line]
