"""What the catalog of runs costs: ``hexapod-ga runs`` over 1,000 run folders.

Makes up N run folders (default 1,000) with the tests' fabricators (``tests/support/
catalog_folders.py``: finished runs with their Parquet logs, runs stopped at a checkpoint,
running ones whose lock a helper process holds, a cut manifest, empty folders) in a temporary
folder, then times the catalog of them: in this process (``listing.catalog``, its table, CSV and
JSON, the fastest of a few repeats, the imports done), and as the command a person types
(``python -m hexapod_ga runs FOLDER``, interpreter start and imports included).

Prints the folders by state, the wall and CPU seconds of each measure and per folder, the load
of the machine meanwhile, and the states the catalog found (they must be those made). The
catalog must stay under 2 s for 1,000 folders.

Run: ``python benchmarks/catalog.py [--folders N] [--repeats R]``.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))  # the tests' fabricators (tests/support/)

SHARE = {"finished": 0.90, "stopped": 0.05, "running": 0.02, "unreadable": 0.01}


def counts_of(n: int) -> dict[str, int]:
    """How many folders of each state among ``n``: mostly finished, as in a sweep."""
    counts = {state: max(1, round(n * share)) for state, share in SHARE.items()}
    counts["empty"] = max(1, n - sum(counts.values()))
    return counts


def time_in_process(root: Path, repeats: int) -> tuple[tuple[float, float], Counter]:
    """Wall and CPU seconds of the fastest catalog of ``root``, and the states it found."""
    from hexapod_ga.tracking import listing

    best = (float("inf"), float("inf"))
    for _ in range(repeats):
        start, cpu = time.perf_counter(), time.process_time()
        entries = listing.catalog(root)
        listing.table(entries), listing.csv_text(entries), listing.json_text(entries)
        best = min(best, (time.perf_counter() - start, time.process_time() - cpu))
    return best, Counter(entry.state.value for entry in entries)


def time_command(root: Path) -> tuple[float, float]:
    """Wall and CPU seconds of ``python -m hexapod_ga runs ROOT``, start-up included."""
    start, before = time.perf_counter(), os.times()
    subprocess.run(
        [sys.executable, "-m", "hexapod_ga", "runs", str(root)],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    after = os.times()
    cpu = (
        after.children_user - before.children_user + after.children_system - before.children_system
    )
    return time.perf_counter() - start, cpu


def main(argv: list[str] | None = None) -> int:
    from common import benchmark_parser

    from hexapod_ga.config.usage import integer

    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument("--folders", type=integer(5), default=1000, help="run folders to make")
    parser.add_argument("--repeats", type=integer(1), default=3, help="in-process repeats")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    from support.catalog_folders import LockHolder, make_folders

    counts = counts_of(args.folders)
    with tempfile.TemporaryDirectory() as scratch:
        start = time.perf_counter()
        made = make_folders(Path(scratch), counts)
        print(f"made {args.folders} run folders in {time.perf_counter() - start:.0f} s: {counts}")
        root = Path(scratch) / "data/runs"
        with LockHolder(made["running"]):
            seconds, found = time_in_process(root, args.repeats)
            command = time_command(root)
    (wall, cpu), (command_wall, command_cpu) = seconds, command
    print(
        f"catalog in this process: {wall:.3f} s wall, {cpu:.3f} s CPU "
        f"({1000 * wall / args.folders:.2f} ms a folder; table, CSV and JSON; fastest of "
        f"{args.repeats})"
    )
    print(
        f"python -m hexapod_ga runs FOLDER: {command_wall:.3f} s wall, {command_cpu:.3f} s CPU "
        "(interpreter start and imports included)"
    )
    print(f"load average (1 min) meanwhile: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"states found: {dict(found)}")
    return 0 if dict(found) == {s: n for s, n in counts.items() if n} else 1  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
