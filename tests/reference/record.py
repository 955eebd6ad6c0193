"""Reference results: do the public commands still give the same outputs?

Runs the project's command lines as subprocesses, into a temporary folder, and reduces every
output to digests of its content; ``values.json`` beside this script holds the digests of the
code they were recorded with. Nothing of ``hexapod_ga`` is imported, so the check holds across a
change of the package's module layout; the subprocesses run the ``src/`` beside this script
(``PYTHONPATH``), whatever ``hexapod_ga`` the environment has installed.

The cases (``--list`` prints their command lines), all seed 0 at the smoke scale:

- ``{engine}-{fitness}-{strategy}``: ``python -m hexapod_ga scale=smoke strategy=S
  sim.engine=E fitness=F seed=0 progress=false out=RUN`` for every strategy (decentralized,
  coev, centralized, cmaes), engine (pybullet, mujoco) and fitness (paper, walking): 16 runs of
  1,500 evaluations of a 0.32 s window. No gait falls in so short a window, so the walking runs give
  the paper runs' tables; their manifests differ.
- ``{engine}-walking-coev-falls``: the same with ``ablate=2 sim.window=1.0 budget=500`` after
  the rest, coev under the walking fitness, in each engine: about a third of their evaluations
  fall (tilt or body contact), with leg 2 disabled.
- Each run: digests of ``evaluations.parquet``, ``generations.parquet``, ``best.json`` and
  ``manifest.json``.
- ``replay``, ``replay-mujoco``: ``python -m hexapod_ga.replay RUN`` of the two ``falls`` runs
  (the PyBullet one's best gait falls at the window's last step): digests of ``gait.parquet``,
  ``gait.json`` and ``contacts.parquet``.
- ``robustness``: ``python -m hexapod_ga.robustness RUN`` of the pybullet-paper-decentralized
  run (17 tests, the MuJoCo one among them): the digest of ``robustness.parquet``.

A replay or robustness case runs the run it reads first, and checks that run too.

``values.json`` was written by the code before two changes that had to leave every result as it
was: the three GAs' cases and the rest at ``fcd59ae`` (before the package was regrouped by
stage), the CMA-ES cases at ``0a72075`` (before the leg count became a setting; six legs are the
default).

Digests are of the content, not of the files' bytes (which embed library versions). A table's is
the sha256 of a canonical text of its column names, Arrow types and values (floats as
``float.hex``, so exact to the bit; any NaN as one ``nan``), with one shorter digest per column to
name the columns that differ. A JSON file's is the sha256 of its canonical JSON (sorted keys),
with one shorter digest per top-level field. Left out, as provenance that differs between
commits, machines or moments and is no result:

- ``manifest.json``: ``git``, ``environment_lock_sha256``, ``code_sha256`` (the code's hash,
  which any change of the code's shape moves), ``packages``, ``blas``, ``python``, ``host``,
  ``started``, ``resumed``, ``finished``, ``simulation_cpu_seconds``; the interpreter's path
  (``command[0]``); the temporary folder, written ``<tmp>`` wherever it appears
  (``config.out``, the command's ``out=``).
- ``generations.parquet``: its clocks, ``wall_time`` and ``cpu_time``.
- ``best.json`` has no such field: all of it is in its digest.

Not digested: ``best.rrd`` (rerun's binary recording, with its own timestamps and versions; its
content is the replay's traces, which ``gait.parquet`` and ``contacts.parquet`` measure),
``evolve.log`` (timestamped lines), ``.hydra/`` (Hydra's runtime record, with paths and
versions; the resolved config is the manifest's).

Each case also keeps a few readable headline numbers (a run's best fitness, ...), compared too.

Usage (inside the environment, from anywhere)::

    python tests/reference/record.py --check              # every case; exit 1 on a difference
    python tests/reference/record.py --check --only replay pybullet-paper-coev
    python tests/reference/record.py --write              # record values.json from this code
    python tests/reference/record.py --list               # the cases and their commands

``--check`` prints one line per case, ``same`` or ``DIFFERENT`` with the files and the columns
or fields that differ. ``--write --only CASE`` replaces only those cases in ``values.json``.
``--out DIR`` runs into DIR (kept, to look at) instead of a temporary folder. The cases run one
after the other, each printing its wall and CPU seconds: the whole set of 17 took 2 min 39 s
(2 min 10 s of CPU) on a shared 2-core machine.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
VALUES = HERE / "values.json"
TMP = "<tmp>"  # how the temporary folder is written in commands and digests

STRATEGIES = ("decentralized", "coev", "centralized", "cmaes")
ENGINES = ("pybullet", "mujoco")
FITNESSES = ("paper", "walking")
SEED = 0
TESTED_RUN = "pybullet-paper-decentralized"

# provenance left out of the digests (the module docstring says why)
MANIFEST_PROVENANCE = (
    "git",
    "environment_lock_sha256",
    "code_sha256",
    "packages",
    "blas",
    "python",
    "host",
    "started",
    "resumed",
    "finished",
    "simulation_cpu_seconds",
)
# the run's clocks (hexapod_ga.runfolder.layout.CLOCK_COLUMNS; this script imports no package code)
EXCLUDED_COLUMNS = {"generations.parquet": ("wall_time", "cpu_time")}
FIELD_DIGEST_LENGTH = 16  # hex digits of a column's or field's digest: enough to tell them apart


# -- digests --------------------------------------------------------------------------------------
def _sha256(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def _canonical_value(value: Any) -> Any:
    if isinstance(value, float):
        return "nan" if math.isnan(value) else float.hex(value)
    if isinstance(value, dict):
        return {str(k): _canonical_value(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_canonical_value(v) for v in value]
    return value  # int, bool, str, None


def _canonical_column(column: pa.ChunkedArray) -> str:
    """A column's values as JSON text, exact to the bit: floats as ``float.hex``."""
    return json.dumps([_canonical_value(v) for v in column.to_pylist()], separators=(",", ":"))


def table_digest(table: pa.Table, excluded: Sequence[str] = ()) -> dict[str, Any]:
    """The digest of a table's content: names, Arrow types and values, in column order.

    Returns ``{"rows", "sha256", "columns": {name: {"type", "sha256"}}}``; the whole table's
    ``sha256`` covers the column order, names, types and values of every column but
    ``excluded``, each column's digest (shortened) only its own type and values.
    """
    columns: dict[str, dict[str, str]] = {}
    whole = hashlib.sha256(f"rows={table.num_rows}\n".encode())
    for name, column in zip(table.column_names, table.columns, strict=True):
        if name in excluded:
            continue
        type_text = str(column.type)
        values = _canonical_column(column)
        whole.update(json.dumps([name, type_text]).encode() + b"\n" + values.encode() + b"\n")
        columns[name] = {
            "type": type_text,
            "sha256": _sha256(type_text + "\n" + values)[:FIELD_DIGEST_LENGTH],
        }
    return {"rows": table.num_rows, "sha256": whole.hexdigest(), "columns": columns}


def parquet_digest(path: Path) -> dict[str, Any]:
    return table_digest(pq.read_table(path), EXCLUDED_COLUMNS.get(path.name, ()))


def _canonical_json(value: Any) -> str:
    return json.dumps(_canonical_value(value), sort_keys=True, separators=(",", ":"))


def json_digest(obj: dict[str, Any]) -> dict[str, Any]:
    """The digest of a JSON object: the whole, and each top-level field (shortened)."""
    return {
        "sha256": _sha256(_canonical_json(obj)),
        "fields": {
            key: _sha256(_canonical_json(obj[key]))[:FIELD_DIGEST_LENGTH] for key in sorted(obj)
        },
    }


def _replace_text(value: Any, old: str, new: str) -> Any:
    if isinstance(value, str):
        return value.replace(old, new)
    if isinstance(value, dict):
        return {k: _replace_text(v, old, new) for k, v in value.items()}
    if isinstance(value, list):
        return [_replace_text(v, old, new) for v in value]
    return value


def manifest_content(manifest: dict[str, Any], tmp: str) -> dict[str, Any]:
    """A manifest without its provenance: the interpreter and the temporary folder named
    ``python`` and ``<tmp>``."""
    content = {k: v for k, v in manifest.items() if k not in MANIFEST_PROVENANCE}
    if content.get("command"):
        content["command"] = ["python", *content["command"][1:]]
    return _replace_text(content, tmp, TMP)


def output_digest(path: Path, tmp: str) -> dict[str, Any]:
    """The digest of one output file, by its kind."""
    if path.suffix == ".parquet":
        return parquet_digest(path)
    obj = json.loads(path.read_text())
    if path.name == "manifest.json":
        obj = manifest_content(obj, tmp)
    return json_digest(obj)


# -- the cases ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Case:
    """One command line and the outputs whose digests it records.

    Attributes:
        name: what ``--only`` takes.
        module: the ``python -m`` module.
        args: its arguments, with ``{run}`` for the run folder it writes or reads.
        run: the run case whose folder it reads (itself for a run).
        outputs: the files of that folder it is judged by.
    """

    name: str
    module: str
    args: tuple[str, ...]
    run: str
    outputs: tuple[str, ...]

    def argv(self, tmp: Path) -> list[str]:
        folder = str(tmp / self.run)
        return ["-m", self.module, *(a.replace("{run}", folder) for a in self.args)]

    @property
    def command(self) -> str:
        """The command line, the temporary folder written ``<tmp>``."""
        return " ".join(["python", *self.argv(Path(TMP))])


RUN_OUTPUTS = ("evaluations.parquet", "generations.parquet", "best.json", "manifest.json")


def _run_case(
    engine: str, fitness: str, strategy: str, extra: tuple[str, ...] = (), label: str = ""
) -> Case:
    """A run at the smoke scale, ``extra`` overrides after the rest, named with ``label``."""
    name = "-".join([engine, fitness, strategy, *([label] if label else [])])
    args = (
        "scale=smoke",
        f"strategy={strategy}",
        f"sim.engine={engine}",
        f"fitness={fitness}",
        *extra,
        f"seed={SEED}",
        "progress=false",
        "out={run}",
    )
    return Case(name, "hexapod_ga", args, name, RUN_OUTPUTS)


# In the smoke scale's 0.32 s window no gait falls, so there the walking fitness scores as the
# paper's does; these runs, in a 1 s window with a leg disabled, fall in about a third of their
# evaluations (and the PyBullet one's best gait falls at the window's last step).
FALLS = ("ablate=2", "sim.window=1.0", "budget=500")
FALLS_RUNS = {engine: _run_case(engine, "walking", "coev", FALLS, "falls") for engine in ENGINES}
REPLAY_OUTPUTS = ("gait.parquet", "gait.json", "contacts.parquet")

CASES: dict[str, Case] = {
    case.name: case
    for case in [
        *(
            _run_case(engine, fitness, strategy)
            for engine in ENGINES
            for fitness in FITNESSES
            for strategy in STRATEGIES
        ),
        *FALLS_RUNS.values(),
        Case(
            "replay", "hexapod_ga.replay", ("{run}",), FALLS_RUNS["pybullet"].name, REPLAY_OUTPUTS
        ),
        Case(
            "replay-mujoco",
            "hexapod_ga.replay",
            ("{run}",),
            FALLS_RUNS["mujoco"].name,
            REPLAY_OUTPUTS,
        ),
        Case(
            "robustness", "hexapod_ga.robustness", ("{run}",), TESTED_RUN, ("robustness.parquet",)
        ),
    ]
}


def headline(case: Case, folder: Path) -> dict[str, Any]:
    """A few readable numbers of a case's outputs."""
    if case.module == "hexapod_ga":
        best = json.loads((folder / "best.json").read_text())
        evaluations = pq.read_table(folder / "evaluations.parquet", columns=["ended", "reused"])
        return {
            "best_fitness": best["fitness"],
            "best_evaluation": best["evaluation"],
            "evaluations": evaluations.num_rows,
            "fell": sum(e not in ("window", "unstable") for e in evaluations["ended"].to_pylist()),
            "reused": sum(evaluations["reused"].to_pylist()),
        }
    if case.module == "hexapod_ga.replay":
        gait = json.loads((folder / "gait.json").read_text())
        return {
            "fitness": gait["fitness"],
            "fitness_matches": gait["fitness_matches"],
            "fell": gait["body"]["fell"],
            "max_tilt_deg": gait["body"]["max_tilt_deg"],
            "mean_duty_factor": gait["measures"]["mean_duty_factor"],
        }
    table = pq.read_table(folder / "robustness.parquet").to_pydict()
    kept = [k for t, k in zip(table["test"], table["fraction_kept"], strict=True) if t != "own"]
    kept = [k for k in kept if not math.isnan(k)]
    return {
        "tests": len(table["test"]),
        "own_fitness": table["own_fitness"][0],
        "median_fraction_kept": float(np.median(kept)) if kept else None,
    }


class CommandFailed(RuntimeError):
    """A case's command exited with an error."""


def run_command(case: Case, tmp: Path) -> tuple[float, float]:
    """Run a case's command; its wall and CPU seconds. Exits with its output if it fails."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO / "src"), env.get("PYTHONPATH")) if p)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, *case.argv(tmp)], cwd=tmp, env=env, capture_output=True, text=True
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise CommandFailed(
            f"{case.name}: exit {done.returncode}: {case.command}\n{done.stdout[-3000:]}"
            f"{done.stderr[-3000:]}"
        )
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def record_case(case: Case, tmp: Path) -> dict[str, Any]:
    """The values.json entry of a case whose command has run in ``tmp``."""
    folder = tmp / case.run
    return {
        "command": case.command,
        "outputs": {name: output_digest(folder / name, str(tmp)) for name in case.outputs},
        "headline": headline(case, folder),
    }


def with_dependencies(names: Iterable[str]) -> list[Case]:
    """The cases to run, in the order of :data:`CASES`: those named and the runs they read."""
    wanted = set(names)
    wanted |= {CASES[name].run for name in list(wanted)}
    return [case for name, case in CASES.items() if name in wanted]


def run_cases(cases: Sequence[Case], tmp: Path) -> dict[str, dict[str, Any]]:
    """Run the cases one after the other, printing progress; their values.json entries."""
    entries: dict[str, dict[str, Any]] = {}
    total_wall = total_cpu = 0.0
    for i, case in enumerate(cases, 1):
        print(f"[{i}/{len(cases)}] {case.name}: {case.command}", flush=True)
        wall, cpu = run_command(case, tmp)
        total_wall, total_cpu = total_wall + wall, total_cpu + cpu
        entries[case.name] = record_case(case, tmp)
        print(f"    {wall:.1f} s wall, {cpu:.1f} s CPU", flush=True)
    print(f"{len(cases)} cases in {total_wall:.1f} s wall, {total_cpu:.1f} s CPU", flush=True)
    return entries


# -- comparison -----------------------------------------------------------------------------------
def differences(expected: dict[str, Any], actual: dict[str, Any]) -> list[str]:
    """What differs between two values.json entries of a case: one text per file or headline."""
    found: list[str] = []
    if expected.get("command") != actual.get("command"):
        found.append(f"command {expected.get('command')!r} -> {actual.get('command')!r}")
    want, got = expected["outputs"], actual["outputs"]
    for name in sorted(set(want) | set(got)):
        if name not in got or name not in want:
            found.append(f"{name} {'missing' if name not in got else 'not recorded'}")
            continue
        a, b = want[name], got[name]
        if a["sha256"] == b["sha256"]:
            continue
        parts: list[str] = []
        if "columns" in a:
            if a["rows"] != b["rows"]:
                parts.append(f"rows {a['rows']} -> {b['rows']}")
            if list(a["columns"]) != list(b["columns"]):
                parts.append(f"columns {list(a['columns'])} -> {list(b['columns'])}")
            changed = [
                c for c in a["columns"] if c in b["columns"] and a["columns"][c] != b["columns"][c]
            ]
            if changed:
                parts.append("column " + ", ".join(changed))
        else:
            fa, fb = a["fields"], b["fields"]
            changed = sorted(k for k in set(fa) | set(fb) if fa.get(k) != fb.get(k))
            parts.append("field " + ", ".join(changed))
        found.append(f"{name}: {'; '.join(parts) or 'content'}")
    for key in sorted(set(expected["headline"]) | set(actual["headline"])):
        a, b = expected["headline"].get(key), actual["headline"].get(key)
        if _canonical_json(a) != _canonical_json(b):
            found.append(f"{key} {a!r} -> {b!r}")
    return found


def check(
    names: Sequence[str], values: Path = VALUES, out: Path | None = None
) -> dict[str, list[str]]:
    """Run the named cases (and the runs they read) and compare them with ``values``; the
    differences per case, printed as it goes, empty lists where a case is the same."""
    recorded = json.loads(values.read_text())["cases"]
    cases = with_dependencies(names)
    with _folder(out) as tmp:
        entries = run_cases(cases, tmp)
    result: dict[str, list[str]] = {}
    for case in cases:
        if case.name not in recorded:
            result[case.name] = ["not in " + values.name]
        else:
            result[case.name] = differences(recorded[case.name], entries[case.name])
        verdict = "same" if not result[case.name] else "DIFFERENT: " + " | ".join(result[case.name])
        print(f"{case.name}: {verdict}", flush=True)
    return result


def write(names: Sequence[str], values: Path = VALUES, out: Path | None = None) -> None:
    """Run the named cases and record them in ``values`` (the other cases kept)."""
    cases = with_dependencies(names)
    with _folder(out) as tmp:
        entries = run_cases(cases, tmp)
    recorded = json.loads(values.read_text())["cases"] if values.is_file() else {}
    recorded.update(entries)
    ordered = {name: recorded[name] for name in CASES if name in recorded}
    document = {
        "about": "Digests of the outputs of these commands; written and checked by record.py",
        "cases": ordered,
    }
    values.write_text(json.dumps(document, indent=1) + "\n")
    print(f"wrote {values} ({len(entries)} cases)", flush=True)


@contextlib.contextmanager
def _folder(out: Path | None) -> Iterator[Path]:
    """A temporary folder, removed afterwards; or ``out``, made and kept."""
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        yield out.resolve()
        return
    with tempfile.TemporaryDirectory(prefix="hexapod-reference-") as tmp:
        yield Path(tmp)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    action = parser.add_mutually_exclusive_group(required=True)
    action.add_argument("--check", action="store_true", help="compare with values.json")
    action.add_argument("--write", action="store_true", help="record values.json")
    action.add_argument("--list", action="store_true", help="print the cases and their commands")
    parser.add_argument("--only", nargs="+", metavar="CASE", choices=list(CASES), help="a subset")
    parser.add_argument("--out", type=Path, help="run into this folder (kept), not a temporary one")
    parser.add_argument("--values", type=Path, default=VALUES, help="default: %(default)s")
    args = parser.parse_args(argv)
    names = args.only or list(CASES)
    if args.list:
        for case in with_dependencies(names):
            print(f"{case.name}: {case.command}")
        return 0
    if args.write:
        try:
            write(names, args.values, args.out)
        except CommandFailed as error:
            print(f"record.py: {error}", file=sys.stderr)
            return 2
        return 0
    try:
        result = check(names, args.values, args.out)
    except CommandFailed as error:
        print(f"record.py: {error}", file=sys.stderr)
        return 2
    different = [name for name, found in result.items() if found]
    print(f"{len(result) - len(different)} same, {len(different)} different")
    return 1 if different else 0


if __name__ == "__main__":
    sys.exit(main())
