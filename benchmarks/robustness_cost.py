"""What one robustness job costs, and how much of it is only importing the code.

Times ``python -m hexapod_ga.robustness`` on a run folder (a copy of its ``manifest.json`` and
``best.json`` in a temporary folder, so the run folder is left alone) as a subprocess, interleaved
with as many bare ``python -c "import hexapod_ga.robustness"``, so that the machine's drift hits
both alike: wall time, and CPU time (user + system) from ``resource.getrusage(RUSAGE_CHILDREN)``.
With ``--reference DIR`` (a checkout of other code, e.g. ``git worktree add DIR main``) the same
two commands of that code (``PYTHONPATH=DIR/src``) take turns with these, and the two jobs'
``robustness.parquet`` are compared. The order of the commands is reversed every other round; one
untimed round goes first. Prints a markdown table of the seconds per run, the import's share of
the job, and, with a reference, the ratios this code / reference.

This code is the ``src`` beside this script (``PYTHONPATH``), whatever ``hexapod_ga`` the
environment has installed. The machine's load matters: compare the ratios, not the seconds.

Run: ``python benchmarks/robustness_cost.py --run RUN_DIR [--repeats 5] [--reference DIR]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import pyarrow.parquet as pq

from hexapod_ga.config.usage import Check, CommandParser, UsageError, integer

REPO = Path(__file__).resolve().parents[1]
# hexapod_ga.runfolder' names, not imported: this process never chooses which code is timed
RUN_FILES = ("manifest.json", "best.json")
OUTPUT = "robustness.parquet"


@dataclass
class Command:
    """One command of one code, and the seconds of its timed runs."""

    code: str  # "this" or "reference"
    what: str  # "robustness job" or "import only"
    argv: list[str]
    env: dict[str, str]
    wall: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)

    def run(self) -> tuple[float, float]:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        out = subprocess.run(self.argv, env=self.env, capture_output=True, text=True)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if out.returncode != 0:
            sys.exit(f"{' '.join(self.argv)} failed (exit {out.returncode}):\n{out.stderr}")
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return wall, cpu


def commands_of(code: str, src: Path, run_dir: Path) -> list[Command]:
    env = {**os.environ, "PYTHONPATH": str(src)}
    return [
        Command(
            code,
            "robustness job",
            [sys.executable, "-m", "hexapod_ga.robustness", str(run_dir)],
            env,
        ),
        Command(
            code,
            "import only",
            [sys.executable, "-c", "import hexapod_ga.robustness"],
            env,
        ),
    ]


def copy_run(run_dir: Path, to: Path) -> Path:
    """The run files the job reads, in a folder of their own (the job writes into it)."""
    to.mkdir(parents=True)
    for name in RUN_FILES:
        shutil.copy2(run_dir / name, to / name)
    return to


def main(argv: list[str] | None = None) -> int:
    parser = CommandParser(
        "benchmarks/robustness_cost.py",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "--run",
        type=Check(
            f"a complete run folder (with {', '.join(RUN_FILES)})",
            Path,
            lambda folder: all((folder / name).is_file() for name in RUN_FILES),
        ),
        required=True,
        metavar="RUN_DIR",
        help="a complete run folder",
    )
    parser.add_argument(
        "--repeats", type=integer(1), default=5, metavar="N", help="timed rounds (5)"
    )
    parser.add_argument(
        "--reference", type=Path, metavar="DIR", help="a checkout of the code to compare with"
    )
    args = parser.parse_args(argv)
    if args.reference is not None and not (args.reference / "src" / "hexapod_ga").is_dir():
        parser.refuse(UsageError("--reference", args.reference, "a checkout with src/hexapod_ga"))

    with tempfile.TemporaryDirectory(prefix="robustness-cost-") as tmp:
        codes = {"this": REPO}
        if args.reference is not None:
            codes["reference"] = args.reference.resolve()
        folders = {code: copy_run(args.run, Path(tmp) / code) for code in codes}
        commands = [
            command
            for code, root in codes.items()
            for command in commands_of(code, root / "src", folders[code])
        ]
        for name, root in codes.items():
            print(f"{name}: {root / 'src'}")
        print(f"run: {args.run}; 1 untimed round, then {args.repeats} timed", flush=True)
        for command in commands:
            command.run()
        for round_ in range(args.repeats):
            for command in commands if round_ % 2 == 0 else commands[::-1]:
                wall, cpu = command.run()
                command.wall.append(wall)
                command.cpu.append(cpu)
            print(f"round {round_ + 1}/{args.repeats} done", file=sys.stderr, flush=True)
        same = None
        if "reference" in folders:
            tables = [pq.read_table(folders[code] / OUTPUT) for code in ("this", "reference")]
            same = tables[0].equals(tables[1])  # columns, types and values; not the metadata

    print()
    print("| code | command | runs | wall s (median) | wall s (mean) | CPU s (mean) |")
    print("|---|---|---|---|---|---|")
    for c in commands:
        print(
            f"| {c.code} | {c.what} | {len(c.wall)} | {statistics.median(c.wall):.3f} "
            f"| {statistics.fmean(c.wall):.3f} | {statistics.fmean(c.cpu):.3f} |"
        )
    print()
    by = {(c.code, c.what): c for c in commands}
    for code in codes:
        job, imp = by[code, "robustness job"], by[code, "import only"]
        print(
            f"import's share of the job ({code}): wall {sum(imp.wall) / sum(job.wall):.1%}, "
            f"CPU {sum(imp.cpu) / sum(job.cpu):.1%}"
        )
    if "reference" in codes:
        for what in ("robustness job", "import only"):
            new, old = by["this", what], by["reference", what]
            rounds = [n / o for n, o in zip(new.wall, old.wall, strict=True)]
            print(
                f"ratio this / reference, {what}: wall {sum(new.wall) / sum(old.wall):.3f} "
                f"(median of rounds {statistics.median(rounds):.3f}), "
                f"CPU {sum(new.cpu) / sum(old.cpu):.3f}"
            )
        print(f"same robustness.parquet columns, types and values: {'yes' if same else 'NO'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
