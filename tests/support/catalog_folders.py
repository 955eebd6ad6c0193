"""Run folders in every state the catalog tells apart, made without a simulation, for the
tracking tests and ``benchmarks/catalog.py``.

Each folder sits where a sweep puts it (``data/runs/pybullet/paper/smoke/{strategy}/ablate-none/
seed-{n}``) and holds what a real one holds in that state: a manifest of the run loop's shape
(``new_manifest`` of a composed config, made once and copied), and

- finished: ``evaluations.parquet``, ``generations.parquet`` (its clocks too), ``best.json``
  (``support.fabricate.synthetic_logs``), the manifest saying complete;
- stopped: a checkpoint (``runfolder.checkpoint``, as the run loop writes it: counters, clocks
  and the generation rows so far) at k evaluations and a journal of k records, the manifest
  saying running (a killed run's);
- running: a stopped run's files, and a process of :class:`LockHolder` holding the folder's
  ``flock`` as the run loop does;
- unreadable: a finished run whose manifest is cut short;
- empty: the folder, with Hydra's files only.
"""

from __future__ import annotations

import copy
import fcntl
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.runfolder.checkpoint import NOTHING, write_checkpoint
from hexapod_ga.runfolder.journal import Journal, journal_records
from hexapod_ga.runfolder.manifest import new_manifest, now
from support.fabricate import synthetic_logs
from support.run_folders import cut_manifest

SCALE = "smoke"
BUDGET = 1500  # the smoke scale's
STRATEGIES = ("decentralized", "coev", "centralized")
STATES = ("finished", "stopped", "running", "unreadable", "empty")


def run_dir(root: Path, strategy: str, seed: int) -> Path:
    return Path(root) / f"data/runs/pybullet/paper/{SCALE}/{strategy}/ablate-none/seed-{seed}"


class Manifests:
    """The manifest of a smoke run of each strategy, composed once, copied for each seed."""

    def __init__(self) -> None:
        self._made: dict[str, dict[str, Any]] = {}

    def of(self, strategy: str, seed: int, folder: Path) -> dict[str, Any]:
        if strategy not in self._made:
            resolved = to_run_config(compose_config([f"strategy={strategy}", f"scale={SCALE}"]))[1]
            self._made[strategy] = new_manifest(resolved)
        manifest = copy.deepcopy(self._made[strategy])
        manifest["config"] |= {"seed": seed, "out": str(folder)}
        return manifest


def _hydra(folder: Path) -> None:
    (folder / ".hydra").mkdir(parents=True, exist_ok=True)
    (folder / ".hydra" / "overrides.yaml").write_text(f"- scale={SCALE}\n")
    (folder / layout.LOCK).write_text("4242\n")  # the pid of a run that ended long ago


def finished(folder: Path, manifest: dict[str, Any]) -> None:
    """A complete run's folder."""
    config = manifest["config"]
    evaluations, generations, best = synthetic_logs(
        config["strategy"]["name"], "none", config["seed"], BUDGET
    )
    generations["cpu_time"] = 0.05 * generations["evaluations"]
    folder.mkdir(parents=True, exist_ok=True)
    _hydra(folder)
    atomic.atomic_write_parquet(folder / layout.EVALUATIONS, evaluations)
    atomic.atomic_write_parquet(folder / layout.GENERATIONS, generations)
    done = int(generations["evaluations"].iloc[-1])
    cpu = float(generations["cpu_time"].iloc[-1])
    manifest |= {"status": "complete", "finished": now(), "evaluations": done}
    atomic.atomic_write_json(folder / layout.MANIFEST, manifest | {"simulation_cpu_seconds": cpu})
    atomic.atomic_write_json(folder / layout.BEST, best)


def stopped(folder: Path, manifest: dict[str, Any], evaluations: int = 300) -> None:
    """A run killed after its checkpoint at ``evaluations`` (whole generations)."""
    config = manifest["config"]
    _, generations, _ = synthetic_logs(config["strategy"]["name"], "none", config["seed"], BUDGET)
    rows = generations[generations["evaluations"] <= evaluations].copy()
    rows["cpu_time"] = 0.05 * rows["evaluations"]
    rows[["fell", "unstable", "reused"]] = 0
    columns = [c for c in rows.columns if c not in ("strategy", "ablate", "seed")]
    generation_rows = [
        {name: (int(v) if isinstance(v, np.integer) else float(v)) for name, v in row.items()}
        for row in rows[columns].to_dict("records")
    ]
    folder.mkdir(parents=True, exist_ok=True)
    _hydra(folder)
    atomic.atomic_write_json(folder / layout.MANIFEST, manifest)
    run = {
        "evaluations": evaluations,
        "generation_rows": generation_rows,
        "best_fitness": float(rows["best_so_far"].iloc[-1]),
        "best_evaluation": 0,
        "best_generation": 0,
        "wall_time": float(rows["wall_time"].iloc[-1]),
        "cpu_time": float(rows["cpu_time"].iloc[-1]),
    }
    genome = robot.mantis().standing_genome()
    tree = {"strategy": {}, "best_genome": genome}
    write_checkpoint(folder / layout.CHECKPOINT, config, run, tree, NOTHING)
    genomes = np.repeat(genome[None], evaluations, axis=0)
    fitness = np.linspace(0.0, 1.0, evaluations)
    records = journal_records(0, 0, np.full(evaluations, -1), fitness, genomes, 0, 10, False)
    journal = Journal(folder / layout.JOURNAL)
    journal.remove()  # a run gone on from an earlier checkpoint: its records from the first
    journal.append(records)


def unreadable(folder: Path, manifest: dict[str, Any]) -> None:
    """A finished run whose manifest is cut short inside a string."""
    finished(folder, manifest)
    cut_manifest(folder)


def empty(folder: Path) -> None:
    """A run folder with nothing of a run in it: Hydra's files only."""
    (folder / ".hydra").mkdir(parents=True)
    (folder / ".hydra" / "overrides.yaml").write_text(f"- scale={SCALE}\n")


def make_folders(root: Path, counts: dict[str, int], manifests: Manifests | None = None):
    """``counts[state]`` folders of each state under ``root`` (seeds counted on across states,
    strategies in turn); returns ``{state: [folders]}``. The running ones need a
    :class:`LockHolder` to run."""
    manifests = Manifests() if manifests is None else manifests
    made: dict[str, list[Path]] = {state: [] for state in STATES}
    n = 0
    for state in STATES:
        for _ in range(counts.get(state, 0)):
            strategy = STRATEGIES[n % len(STRATEGIES)]
            folder = run_dir(root, strategy, n)
            manifest = manifests.of(strategy, n, folder)
            if state == "empty":
                empty(folder)
            elif state in ("stopped", "running"):
                stopped(folder, manifest, 300 if strategy == "coev" else 250)
            else:
                {"finished": finished, "unreadable": unreadable}[state](folder, manifest)
            made[state].append(folder)
            n += 1
    return made


HOLDER = """
import fcntl, os, sys
fds = [os.open(os.path.join(path, ".lock"), os.O_RDWR | os.O_CREAT) for path in sys.argv[1:]]
for fd in fds:
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
print("locked", flush=True)
sys.stdin.read()
"""


class LockHolder:
    """A process that holds the ``flock`` of each folder, as a run holds its folder's, until
    closed (``with LockHolder(folders) as holder: holder.pid``)."""

    def __init__(self, folders: list[Path]) -> None:
        self.folders = [str(folder) for folder in folders]
        self.process: subprocess.Popen | None = None

    def __enter__(self) -> LockHolder:
        self.process = subprocess.Popen(
            [sys.executable, "-c", HOLDER, *self.folders],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        assert self.process.stdout.readline().strip() == "locked"
        return self

    @property
    def pid(self) -> int:
        return self.process.pid

    def __exit__(self, *exc) -> None:
        self.process.stdin.close()
        self.process.wait(timeout=30)


def locked_here(folder: Path) -> bool:
    """Whether the folder's lock is free for this process to take (and give back at once):
    what a run starting now would find."""
    fd = os.open(Path(folder) / layout.LOCK, os.O_RDWR)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)
    return False


def wait_for(predicate, timeout: float = 120.0, step: float = 0.05) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise TimeoutError("waited too long")
        time.sleep(step)
