"""What the live view costs a run: the same run without and with ``viewer=live``, side by side.

Runs ``python -m hexapod_ga`` twice in a temporary folder, one after the other (default: the
demo scale, decentralized, seed 0: 600 evaluations of a 4.16 s window), once plain and once
streaming to a rerun viewer: a gRPC server (``rerun --serve-grpc``) started here on rerun's
port 9876, or the viewer already listening there. Each run's CPU seconds are its process's
(user and system, evaluation workers included), read when it ends; the viewer's own are not
the run's. The outputs of the two runs are compared too: the same bytes
(``evaluations.parquet``, ``best.json``; ``generations.parquet`` but its clocks).

Prints a table: wall and CPU seconds of each run, the live view's extra CPU in percent (it must
stay at or under 10 %), how many best gaits it drew, and whether the outputs are the same.

Run: ``python benchmarks/live_cost.py [--scale demo] [--strategy decentralized] [KEY=VALUE ...]``.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PORT = 9876  # rerun's default, where the live view streams


def timed_run(folder: Path, overrides: list[str]) -> tuple[float, float, str]:
    """Wall and CPU seconds of one run in ``folder``, and its output (both streams)."""
    before, start = os.times(), time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "hexapod_ga", "progress=false", *overrides],
        cwd=folder,
        capture_output=True,
        text=True,
        check=True,
    )
    wall, after = time.perf_counter() - start, os.times()
    cpu = (
        after.children_user - before.children_user + after.children_system - before.children_system
    )
    return wall, cpu, done.stdout + done.stderr


def listening(port: int) -> bool:
    with socket.socket() as probe:
        return probe.connect_ex(("127.0.0.1", port)) == 0


def start_viewer() -> subprocess.Popen | None:
    """A rerun gRPC server on :data:`PORT`, unless a viewer already listens there."""
    if listening(PORT):
        return None
    server = subprocess.Popen(
        [str(Path(sys.executable).with_name("rerun")), "--serve-grpc", "--port", str(PORT)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # its own group: the wrapper script and the viewer it starts
    )
    deadline = time.monotonic() + 60
    while not listening(PORT):
        if time.monotonic() > deadline:
            raise RuntimeError(f"no rerun server on port {PORT} after 60 s")
        time.sleep(0.2)
    return server


def same_outputs(plain: Path, live: Path) -> bool:
    import pandas as pd

    from hexapod_ga.runfolder import layout

    for name in (layout.EVALUATIONS, layout.BEST):
        if (plain / name).read_bytes() != (live / name).read_bytes():
            return False
    clocks = list(layout.CLOCK_COLUMNS)
    tables = [pd.read_parquet(f / layout.GENERATIONS).drop(columns=clocks) for f in (plain, live)]
    return tables[0].equals(tables[1])


def best_gaits(run_dir: Path) -> int:
    """How many best gaits the live view drew: the generations that raised the run's best."""
    import numpy as np
    import pandas as pd

    from hexapod_ga.runfolder import layout

    generations = pd.read_parquet(run_dir / layout.GENERATIONS)
    best = generations.groupby("generation")["best_so_far"].max().to_numpy()
    return int(np.count_nonzero(np.diff(np.concatenate([[-np.inf], best])) > 0))


def main(argv: list[str] | None = None) -> int:
    from common import benchmark_parser

    from hexapod_ga.runfolder import layout

    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument("--scale", default="demo", help="the runs' scale")
    parser.add_argument("--strategy", default="decentralized", help="the runs' strategy")
    parser.add_argument("overrides", nargs="*", metavar="KEY=VALUE", help="more of the run's keys")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    run = [f"scale={args.scale}", f"strategy={args.strategy}", "seed=0", *args.overrides]
    with tempfile.TemporaryDirectory() as scratch:
        plain_dir, live_dir = Path(scratch, "plain"), Path(scratch, "live")
        plain_dir.mkdir(), live_dir.mkdir()
        server = start_viewer()
        try:
            plain = timed_run(plain_dir, run)
            live = timed_run(live_dir, [*run, "viewer=live"])
        finally:
            if server is not None:
                os.killpg(server.pid, signal.SIGTERM)
                server.wait(timeout=30)
        (plain_run,) = (plain_dir / "data/runs").rglob(layout.MANIFEST)
        (live_run,) = (live_dir / "data/runs").rglob(layout.MANIFEST)
        same = same_outputs(plain_run.parent, live_run.parent)
        drawn = best_gaits(live_run.parent)
    extra = 100 * (live[1] - plain[1]) / plain[1]
    print(f"the run: {' '.join(run)}")
    print("| run | wall s | CPU s |\n|---|---|---|")
    print(f"| plain | {plain[0]:.1f} | {plain[1]:.1f} |")
    print(f"| viewer=live | {live[0]:.1f} | {live[1]:.1f} |")
    print(f"the live view's extra CPU: {extra:+.1f} % (at most 10 %), {drawn} best gaits drawn")
    print("the viewer: " + ("a rerun server started here" if server else "one already listening"))
    print(f"outputs the same bytes: {'yes' if same else 'NO'}")
    print(f"load average (1 min) at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
