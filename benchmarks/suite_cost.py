"""Where the test suite's CPU goes: the CPU seconds of every test, summed by module, with the
suite run as ``make test`` runs it (pytest-xdist workers, ``--dist loadgroup``).

This file is also the pytest plugin that measures: each worker loads it (``-p suite_cost``) and
writes, for every test, the CPU time of its own process and of the processes it waited for
(``getrusage``: ``RUSAGE_SELF`` + ``RUSAGE_CHILDREN``) from the test's setup to its teardown, and
the wall time. A module or session fixture's cost lands on the first test that asks for it.
Jobs that SLURM runs are not the test's children and are not counted.

Prints markdown tables: CPU s by module, the costliest tests, each worker's CPU and wall time,
when it finished and its last test (the last to finish is the suite's wall time), and how many
workers were running a test in each tenth of the suite's time (a tail where fewer than the cores
are busy is time a different order of the tests could save); exits with pytest's exit code.

Run: ``python benchmarks/suite_cost.py [--workers 3] [--top 25] [-- PYTEST_ARGS ...]``, from the
repository with ``.venv`` set up (``make setup``), e.g. ``-- -m "not slow"``.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import pytest

RECORDS = "HEXAPOD_SUITE_COST_DIR"  # where the workers write their records


def _cpu_seconds() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    waited = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + waited.ru_utime + waited.ru_stime


# -- the plugin: loaded in every pytest worker --------------------------------------------------
@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    cpu, start = _cpu_seconds(), time.monotonic()
    yield
    folder = os.environ.get(RECORDS)
    if folder is None:
        return
    end = time.monotonic()  # one clock for every process of the machine
    record = {
        "test": item.nodeid,
        "worker": os.environ.get("PYTEST_XDIST_WORKER", "main"),
        "cpu": _cpu_seconds() - cpu,
        "wall": end - start,
        "start": start,
        "end": end,
    }
    with open(Path(folder) / f"{record['worker']}.jsonl", "a") as out:
        out.write(json.dumps(record) + "\n")


# -- the command ---------------------------------------------------------------------------------
def read_records(folder: Path) -> list[dict]:
    return [json.loads(line) for path in sorted(folder.glob("*.jsonl")) for line in path.open()]


def tables(records: list[dict], top: int) -> str:
    """The three markdown tables of the records."""
    total = sum(r["cpu"] for r in records)
    modules: dict[str, float] = defaultdict(float)
    workers: dict[str, list[float]] = defaultdict(lambda: [0.0, 0.0, 0])
    for r in records:
        modules[r["test"].split("::")[0]] += r["cpu"]
        worker = workers[r["worker"]]
        worker[0] += r["cpu"]
        worker[1] += r["wall"]
        worker[2] += 1
    lines = [f"{len(records)} tests, {total:.0f} CPU s in all", ""]
    lines += ["| module | CPU s | share |", "|---|---|---|"]
    for module, cpu in sorted(modules.items(), key=lambda kv: -kv[1]):
        lines.append(f"| {module} | {cpu:.1f} | {cpu / total:.0%} |")
    lines += ["", f"| the {top} costliest tests | CPU s | wall s |", "|---|---|---|"]
    for r in sorted(records, key=lambda r: -r["cpu"])[:top]:
        lines.append(f"| {r['test']} | {r['cpu']:.1f} | {r['wall']:.1f} |")
    first = min(r["start"] for r in records)
    last: dict[str, dict] = {}  # each worker's last test to end
    for r in records:
        if r["worker"] not in last or r["end"] > last[r["worker"]]["end"]:
            last[r["worker"]] = r
    lines += ["", "| worker | tests | CPU s | wall s | done at (s) | its last test |"]
    lines.append("|---|---|---|---|---|---|")
    for name, (cpu, wall, count) in sorted(workers.items()):
        done = last[name]["end"] - first
        lines.append(
            f"| {name} | {count} | {cpu:.0f} | {wall:.0f} | {done:.0f} | {last[name]['test']} |"
        )
    span = max(r["end"] for r in last.values()) - first
    lines += ["", busy_workers(records, first, span)]
    return "\n".join(lines)


def busy_workers(records: list[dict], first: float, span: float, slices: int = 10) -> str:
    """How many workers were running a test, on average, in each tenth of the suite's wall time:
    fewer than the cores at the end is a tail that a different order of the tests would fill."""
    width = span / slices
    cells = []
    for k in range(slices):
        low, high = first + k * width, first + (k + 1) * width
        busy = sum(max(0.0, min(r["end"], high) - max(r["start"], low)) for r in records)
        cells.append(f"{busy / width:.1f}")
    head = " | ".join(f"{k * 10}–{(k + 1) * 10} %" for k in range(slices))
    return "\n".join(
        [
            f"| workers busy, by tenth of {span:.0f} s | {head} |",
            "|---" * (slices + 1) + "|",
            f"| mean | {' | '.join(cells)} |",
        ]
    )


def main(argv: list[str] | None = None) -> int:
    from common import benchmark_parser

    from hexapod_ga.config import robot
    from hexapod_ga.config.usage import integer

    argv = sys.argv[1:] if argv is None else argv
    pytest_args = argv[argv.index("--") + 1 :] if "--" in argv else []
    own = argv[: argv.index("--")] if "--" in argv else argv
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument(
        "--workers", type=integer(0), default=3, help="pytest-xdist workers (0: one process)"
    )
    parser.add_argument("--top", type=integer(1), default=25, help="how many tests to list")
    args = parser.parse_args(own)
    with tempfile.TemporaryDirectory(prefix="suite-cost-") as folder:
        env = {
            **os.environ,
            RECORDS: folder,
            "PYTHONPATH": os.pathsep.join(
                [str(Path(__file__).parent), *filter(None, [os.environ.get("PYTHONPATH")])]
            ),
        }
        command = [sys.executable, "-m", "pytest", "-p", "suite_cost", "-q"]
        command += ["-n", str(args.workers), "--dist", "loadgroup", *pytest_args]
        done = subprocess.run(command, cwd=robot.REPO_ROOT, env=env)
        records = read_records(Path(folder))
    if records:
        print(tables(records, args.top))
    return done.returncode


if __name__ == "__main__":
    sys.exit(main())
