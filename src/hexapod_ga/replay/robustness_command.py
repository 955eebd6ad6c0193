"""``python -m hexapod_ga.robustness RUN_DIR``: the robustness tests of a run's best gait, written
into ``robustness.parquet`` (:mod:`hexapod_ga.replay.robustness_tests`)."""

from __future__ import annotations

import argparse
import logging
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from hexapod_ga.replay import robustness_tests
from hexapod_ga.replay.robustness_tests import (
    OUTPUT,
    OWN,
    USAGE_ERROR,
    RunFolderError,
    log,
    median_kept,
    robustness_of_run,
)
from hexapod_ga.runfolder import atomic


# -- command line -----------------------------------------------------------------------------
class _Parser(argparse.ArgumentParser):
    """argparse, with a usage mistake reported on one line (and exit code 2)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(USAGE_ERROR, f"{self.prog}: error: {message}\n")


def main(argv: Sequence[str] | None = None) -> int:
    parser = _Parser(
        prog="python -m hexapod_ga.robustness",
        description=robustness_tests.__doc__.split("\n\n")[0]
        + " Writes robustness.parquet into the run folder.",
    )
    parser.add_argument("run_dir", type=Path, help="a complete run folder (with best.json)")
    args = parser.parse_args(argv)
    # progress on stdout, one line per test (the Snakemake job's log)
    handler = logging.StreamHandler(sys.stdout)
    handler.setFormatter(logging.Formatter("%(message)s"))
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    start = time.perf_counter()
    try:
        table = robustness_of_run(args.run_dir)
    except RunFolderError as exc:
        parser.exit(
            USAGE_ERROR,
            f"{parser.prog}: error: RUN_DIR={args.run_dir} is not allowed: a complete run "
            f"folder ({exc})\n",
        )
    finally:
        log.removeHandler(handler)
    path = args.run_dir / OUTPUT
    atomic.atomic_write_table(path, table)
    tested = sum(family != OWN for family in table["family"].to_pylist())
    print(
        f"wrote {path}: {tested} tests, median fraction kept {median_kept(table):.3f}, "
        f"in {time.perf_counter() - start:.1f} s"
    )
    return 0
