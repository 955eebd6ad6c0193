"""What exact reuse saves: the same run with and without it, started side by side.

Runs ``python -m hexapod_ga`` twice at once (one process per core), with ``reuse=true`` and
``reuse=false`` and otherwise the same overrides (by default the centralized GA at the demo
scale, whose elites come back every generation), into fresh folders. Prints each run's wall
time, their ratio, the fraction of evaluations that were reused, and whether the two
``evaluations.parquet`` agree in every column but ``reused`` (they must: a gait's fitness is
bit-identical every time). With ``--reference RUN_DIR`` it also compares the reused run with an
earlier run's ``evaluations.parquet`` (e.g. one made by an older commit) in the columns that one
has.

Run: ``python benchmarks/reuse.py [--rounds 1] [-- strategy=centralized scale=demo ...]``.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
from common import benchmark_parser, run_folder

from hexapod_ga.config.usage import UsageError, integer
from hexapod_ga.evolve.compose import compose_config, to_run_config

DEFAULT_OVERRIDES = ["strategy=centralized", "scale=demo", "seed=0"]


def start(overrides: list[str], reuse: bool, out: Path) -> tuple[subprocess.Popen, float]:
    command = [
        sys.executable,
        "-m",
        "hexapod_ga",
        *overrides,
        f"reuse={'true' if reuse else 'false'}",
        "progress=false",
        f"out={out}",
    ]
    return subprocess.Popen(command, stdout=subprocess.DEVNULL), time.monotonic()


def main(argv: list[str] | None = None) -> int:
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument(
        "--rounds", type=integer(1), default=1, help="pairs of runs, one after another"
    )
    parser.add_argument(
        "--reference",
        type=run_folder("evaluations.parquet"),
        help="a run folder to compare columns with",
    )
    parser.add_argument(
        "overrides", nargs="*", help=f"run overrides (default: {DEFAULT_OVERRIDES})"
    )
    args = parser.parse_args(argv)
    overrides = args.overrides or DEFAULT_OVERRIDES
    try:  # the runs' configuration, checked as the run command checks it, before they start
        to_run_config(compose_config(overrides))
    except UsageError as error:
        parser.refuse(error)
    print(f"python -m hexapod_ga {' '.join(overrides)}, reuse=true and reuse=false side by side")
    with tempfile.TemporaryDirectory(prefix="reuse-benchmark-") as tmp:
        for round_ in range(args.rounds):
            folders = {reuse: Path(tmp) / f"{round_}-{reuse}" for reuse in (True, False)}
            started = {reuse: start(overrides, reuse, folders[reuse]) for reuse in folders}
            wall = {}
            for reuse, (process, t0) in started.items():
                if process.wait() != 0:
                    print(f"the run with reuse={reuse} failed (exit {process.returncode})")
                    return 1
                wall[reuse] = time.monotonic() - t0
            with_reuse = pd.read_parquet(folders[True] / "evaluations.parquet")
            without = pd.read_parquet(folders[False] / "evaluations.parquet")
            same = with_reuse.drop(columns="reused").equals(without.drop(columns="reused"))
            print(
                f"round {round_ + 1}: with reuse {wall[True]:.1f} s, without {wall[False]:.1f} s "
                f"(ratio {wall[False] / wall[True]:.2f}x); {with_reuse['reused'].mean():.1%} of "
                f"{len(with_reuse)} evaluations reused; identical but for `reused`: {same}"
            )
            if args.reference is not None:
                reference = pd.read_parquet(args.reference / "evaluations.parquet")
                shared = [c for c in reference.columns if c in with_reuse.columns]
                equal = with_reuse[shared].equals(reference[shared])
                print(f"  against {args.reference}: {len(shared)} columns identical: {equal}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
