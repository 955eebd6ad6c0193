"""``hexapod-ga``, and ``python -m hexapod_ga``: the command family's one entry point.

==============================  ===============================================================
command                         what
==============================  ===============================================================
``hexapod-ga [KEY=VALUE ...]``  one run (``hexapod_ga.evolve.command``: Hydra's overrides,
                                ``-m`` sweeps, ``--help``), as it always was; ``viewer=live``
                                streams it to the rerun viewer (``hexapod_ga.tracking``)
``hexapod-ga runs [FOLDER]``    the catalog of runs, their export to MLflow, a finished run's
                                evolution as a recording (``hexapod_ga.tracking.runs_command``)
==============================  ===============================================================

It sits outside the stages, as ``blas`` does: the run's command is below the tracking stage,
which it may not import, so this module gives it the live view's watcher. Output cut short by
a closed pipe (``hexapod-ga --help | head -3``) ends the command quietly, as a shell tool ends.
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING

from hexapod_ga.config.settings import Viewer

if TYPE_CHECKING:
    from hexapod_ga.config.settings import RunConfig
    from hexapod_ga.evolve.watch import Watcher

RUNS = "runs"


def main() -> None:
    """Dispatch ``sys.argv`` to the catalog (``runs``) or to the run's command."""
    try:
        if sys.argv[1:2] == [RUNS]:
            from hexapod_ga.tracking.runs_command import main as runs

            code = runs(sys.argv[2:])
        else:
            from hexapod_ga.evolve.command import main as evolve

            code = evolve(watcher_for=watcher_for)
        sys.stdout.flush()
    except BrokenPipeError:
        _quiet_stdout()
        sys.exit(1)
    sys.exit(code)


def watcher_for(cfg: RunConfig) -> Watcher | None:
    """A run's watcher: the live view for ``viewer=live`` (its libraries loaded only then)."""
    if Viewer(cfg.viewer) is Viewer.none:
        return None
    from hexapod_ga.tracking.live_view import LiveView

    return LiveView(cfg)


def _quiet_stdout() -> None:
    """Point stdout at /dev/null: the reader is gone, and the interpreter's last flush at exit
    would raise BrokenPipeError again (Python's docs, "Note on SIGPIPE")."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
