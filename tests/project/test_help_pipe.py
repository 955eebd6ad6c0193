"""`hexapod-ga --help | head -3`, as a newcomer types it: the page's first three lines and no
traceback (the reader gone, the command ends quietly: hexapod_ga.cli)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

COMMAND = Path(sys.executable).parent / "hexapod-ga"  # the console script pip installed


@pytest.mark.skipif(not COMMAND.exists() or not shutil.which("head"), reason="no hexapod-ga")
def test_the_help_page_cut_by_head_has_no_traceback(tmp_path):
    out = subprocess.run(
        ["bash", "-c", f"set -o pipefail; '{COMMAND}' --help | head -3"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.stderr == ""
    assert len(out.stdout.splitlines()) == 3
    assert out.stdout.startswith("hexapod_ga: evolve walking gaits")
    assert out.returncode in (0, 1)  # 1 only if the page outran head's read
