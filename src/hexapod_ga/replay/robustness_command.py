"""``python -m hexapod_ga.robustness RUN_DIR``: the robustness tests of a run's best gait, written
into ``robustness.parquet`` (:mod:`hexapod_ga.replay.robustness_tests`)."""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from hexapod_ga.config.usage import CommandParser
from hexapod_ga.replay import robustness_tests
from hexapod_ga.replay.finished_run import RunFolderError, refusal
from hexapod_ga.replay.robustness_tests import (
    OUTPUT,
    OWN,
    log,
    median_kept,
    robustness_of_run,
)
from hexapod_ga.runfolder import atomic


def main(argv: Sequence[str] | None = None) -> int:
    parser = CommandParser(
        "hexapod_ga.robustness",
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
        parser.refuse(refusal(args.run_dir, exc))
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
