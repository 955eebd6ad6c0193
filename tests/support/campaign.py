"""The folders the broken-file campaign strikes, made once with the real engine at the smoke
scale, and each door that reads them: its command line's arguments and its ``main``.

- ``piece/``: a sweep's folder of one run: the run (one generation, replayed and tested after
  evolution) under ``data/runs/``, its setting's summaries under ``data/summary/``, made by the
  doors themselves from the run's folder;
- ``half/``: a run stopped (as Ctrl-C stops it) after its first checkpoint, with Hydra's record
  and log.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import sys
import textwrap
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.runfolder import layout
from support.broken_files import INT64_MAX, KINDS, Target
from support.run_folders import _hydra_files as hydra_files  # Hydra's files, made up

RUN_PATH = Path("data/runs/pybullet/paper/smoke/decentralized/ablate-none/seed-0")
SUMMARY_PATH = Path("data/summary/pybullet/paper/smoke")
COMPLETE = ("scale=smoke", "budget=50", "progress=false")  # one generation of 50
HALF_RUN = ("scale=smoke", "budget=100", "progress=false")  # two; stopped after the first
SETTING = ("--engine", "pybullet", "--scale", "smoke")


@dataclass(frozen=True)
class Folders:
    """The campaign's folders (the module's docstring), under ``root``."""

    root: Path

    @property
    def run(self) -> Path:
        return self.root / "piece" / RUN_PATH

    @property
    def summary(self) -> Path:
        return self.root / "piece" / SUMMARY_PATH

    @property
    def half(self) -> Path:
        return self.root / "half"

    def file(self, folder: str, name: str) -> Path:
        """The file ``name`` of the campaign's ``folder`` (:data:`RUN`, :data:`SUMMARY`,
        :data:`HALF`)."""
        return {RUN: self.run, SUMMARY: self.summary, HALF: self.half}[folder] / name

    def copy(self, to: Path) -> Folders:
        """The folders copied under ``to`` (with an ``outside/`` folder beside them)."""
        for name in ("piece", "half"):
            shutil.copytree(self.root / name, to / name, symlinks=True)
        (to / "outside").mkdir()
        return Folders(to)


class _StopAfterFirst:
    """A watcher that stops the run after its first generation, as Ctrl-C does."""

    def seen(self, generation) -> None:
        raise KeyboardInterrupt

    def close(self) -> None:
        pass


def _evolve(folder: Path, overrides: tuple[str, ...], stop: bool = False) -> None:
    from hexapod_ga.evolve.loop import run

    cfg, resolved = to_run_config(compose_config([*overrides, f"out={folder}"]))
    with contextlib.suppress(KeyboardInterrupt):
        run(cfg, folder, resolved, watcher=_StopAfterFirst() if stop else None)


@contextlib.contextmanager
def _cwd(folder: Path):
    before = Path.cwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(before)


def make_folders(root: Path) -> Folders:
    from hexapod_ga.replay import best_gait, robustness_command
    from hexapod_ga.report.summaries import aggregate
    from hexapod_ga.report.tables import gait_summary, robustness_summary

    folders = Folders(root)
    _evolve(folders.run, COMPLETE)
    hydra_files(folders.run, list(COMPLETE))
    best_gait.main([str(folders.run)])
    robustness_command.main([str(folders.run)])
    summary = SUMMARY_PATH
    with _cwd(root / "piece"):  # the summaries name the run by its path in the sweep's folder
        aggregate.main(
            [
                *SETTING,
                *("--fitness", "paper"),
                *("--curves", str(summary / "curves.parquet")),
                *("--finals", str(summary / "finals.parquet")),
                *("--meta", str(summary / "meta.json")),
                str(RUN_PATH),
            ]
        )
        gait_summary.main(
            [
                *("--runs", str(RUN_PATH)),
                *("--summary-out", str(summary / "gait_runs.parquet")),
                str(summary / "contacts.parquet"),
                *("--parquet", str(summary / "gaits.parquet")),
            ]
        )
        robustness_summary.main(
            [
                str(RUN_PATH),
                *SETTING,
                *("--summary-out", str(summary / "robustness.parquet")),
                str(summary / "robustness.json"),
            ]
        )
    _evolve(folders.half, HALF_RUN, stop=True)
    hydra_files(folders.half, list(HALF_RUN))
    return folders


# -- the doors: their command lines, called in-process or in a subprocess -------------------
def _summary_out(out: Path) -> list[str]:
    return ["--curves", str(out / "c"), "--finals", str(out / "f"), "--meta", str(out / "m")]


def command_lines(f: Folders, out: Path) -> dict[str, list[str]]:
    """Each door by its program's name: its arguments on the folders (outputs go to ``out``)."""
    return {
        "hexapod_ga": [*HALF_RUN, f"out={f.half}"],
        "hexapod_ga.replay": [str(f.run)],
        "hexapod_ga.robustness": [str(f.run)],
        "hexapod_ga.report.summaries.aggregate": [
            *SETTING,
            "--fitness",
            "paper",
            *_summary_out(out),
            str(f.run),
        ],
        "hexapod_ga.report.tables.gait_summary": [
            *("--runs", str(f.run), "--summary-out", str(out / "g"), str(out / "c"))
        ],
        "hexapod_ga.report.tables.robustness_summary": [
            *(str(f.run), *SETTING, "--summary-out", str(out / "r"), str(out / "j"))
        ],
        "hexapod_ga.report.pieces": ["--out", str(out / "joined"), str(f.summary)],
    }


def _run_command(args: list[str]) -> None:
    from hexapod_ga.evolve import command

    sys.argv = ["hexapod_ga", *args]
    command.main()


def doors() -> dict[str, Callable[[list[str]], None]]:
    """Each door by its program's name: its ``main``, called in-process with its arguments."""
    from hexapod_ga.replay import best_gait, robustness_command
    from hexapod_ga.report import pieces
    from hexapod_ga.report.summaries import aggregate
    from hexapod_ga.report.tables import gait_summary, robustness_summary

    return {
        "hexapod_ga": _run_command,
        "hexapod_ga.replay": best_gait.main,
        "hexapod_ga.robustness": robustness_command.main,
        "hexapod_ga.report.summaries.aggregate": aggregate.main,
        "hexapod_ga.report.tables.gait_summary": gait_summary.main,
        "hexapod_ga.report.tables.robustness_summary": robustness_summary.main,
        "hexapod_ga.report.pieces": pieces.main,
    }


# -- the campaign: each file, the doors that read it, the kinds of breaking each is tried with --
RUN, SUMMARY, HALF = "run", "summary", "half"
REPLAY, ROBUSTNESS = "hexapod_ga.replay", "hexapod_ga.robustness"
RUN_DOOR = "hexapod_ga"
GAITS = "hexapod_ga.report.tables.gait_summary"
TESTS = "hexapod_ga.report.tables.robustness_summary"
JOIN = "hexapod_ga.report.pieces"
AGGREGATE = "hexapod_ga.report.summaries.aggregate"
# the join's name in its one line (its argparse's)
PROGRAMS = {JOIN: "python -m hexapod_ga.report.pieces"}
ALL = None  # every kind that applies to the file
FOOTER = ("cut short", "a folder", "a symbolic link")  # a door that reads the rows' count only
OUTPUT = ("a folder",)  # a file a door writes (atomically: a link is replaced, not followed)

MANIFEST = Target(
    layout.MANIFEST,
    "json",
    number=("config", "sim", "window"),
    integer=("config", "seed"),
    drop=("config",),
    harm=("config", "strategy", "name"),
)
GAIT_ROW = dict(number="fitness", drop="mean_duty_factor", huge=("mean_duty_factor", 1e300))
TEST_ROWS = dict(number="fitness", drop="fraction_kept", harm="strategy", huge=("seed", INT64_MAX))
CURVE = ("best_so_far", "effective_generation", "best_so_far")
FINALS = dict(number="best_fitness", drop="best_fitness", harm="strategy", huge=("seed", INT64_MAX))
META = dict(number=("window",), integer=("common_evaluations",), drop=("runs",))
META["harm"] = ("runs", 0, "strategy")
ROBUSTNESS_META = dict(
    number=("window",), integer=("runs_tested",), drop=("runs",), harm=("runs", 0, "strategy")
)
# (folder, target) -> {door: the kinds it is tried with}
READERS: dict[tuple[str, Target], dict[str, tuple[str, ...] | None]] = {
    (HALF, MANIFEST): {RUN_DOOR: ALL},
    (HALF, Target(layout.CHECKPOINT, "checkpoint")): {RUN_DOOR: ALL},
    (HALF, Target(layout.JOURNAL, "journal")): {RUN_DOOR: ALL},
    (HALF, Target(layout.LOCK, "place")): {RUN_DOOR: ALL},
    (HALF, Target(".hydra/config.yaml", "place")): {RUN_DOOR: ALL},
    (HALF, Target("evolve.log", "place")): {RUN_DOOR: ALL},
    (RUN, MANIFEST): {REPLAY: ALL, ROBUSTNESS: ALL, AGGREGATE: ALL, TESTS: ALL},
    (RUN, Target(layout.BEST, "json", ("fitness",), ("evaluation",), ("genome",))): {
        REPLAY: ALL,
        ROBUSTNESS: ALL,
        AGGREGATE: ALL,
    },
    (RUN, Target(layout.EVALUATIONS, "parquet", "fitness", "evaluation", "fitness")): {
        AGGREGATE: ALL,
        TESTS: FOOTER,
    },
    (
        RUN,
        Target(layout.GENERATIONS, "parquet", "best_so_far", "effective_generation", "best_so_far"),
    ): {REPLAY: ALL, AGGREGATE: ALL},
    (RUN, Target(layout.GAIT_PARQUET, "parquet", **GAIT_ROW, harm="strategy")): {GAITS: ALL},
    (RUN, Target(layout.CONTACTS, "parquet", "time", "step", "time")): {GAITS: ALL},
    (RUN, Target(layout.ROBUSTNESS, "parquet", **TEST_ROWS)): {TESTS: ALL},
    **{
        (RUN, Target(name, "output")): {REPLAY: OUTPUT}
        for name in (layout.RECORDING, layout.GAIT_JSON, layout.GAIT_PARQUET, layout.CONTACTS)
    },
    (RUN, Target(layout.ROBUSTNESS, "output")): {ROBUSTNESS: OUTPUT},
    (SUMMARY, Target("curves.parquet", "parquet", *CURVE, harm="strategy")): {JOIN: ALL},
    (SUMMARY, Target("finals.parquet", "parquet", **FINALS)): {JOIN: ALL},
    (SUMMARY, Target("meta.json", "json", **META)): {JOIN: ALL},
    (SUMMARY, Target("gait_runs.parquet", "parquet", **GAIT_ROW, harm="strategy")): {JOIN: ALL},
    (SUMMARY, Target("contacts.parquet", "parquet", "time", "step", "time", harm="run")): {
        JOIN: ALL
    },
    (SUMMARY, Target("robustness.parquet", "parquet", **TEST_ROWS)): {JOIN: ALL},
    (SUMMARY, Target("robustness.json", "json", **ROBUSTNESS_META)): {JOIN: ALL},
}


def _cases() -> list[tuple[str, Target, str, str]]:
    cases = []
    for (folder, target), readers in READERS.items():
        for door, kinds in readers.items():
            for kind in target.kinds if kinds is ALL else kinds:
                cases.append((folder, target, door, kind))
    return cases


CASES = _cases()


# One case a door in a subprocess: its command line's own answer (the cases above call the
# doors in-process). (folder, target, kind) of a file the door reads.
# (the files a door reads: not those it writes, which share their names)
BY_TARGET = {
    (folder, target.name): (folder, target) for folder, target in READERS if target.form != "output"
}
SUBPROCESS_CASES = {
    RUN_DOOR: (HALF, layout.CHECKPOINT, "made to harm"),
    REPLAY: (RUN, layout.BEST, "NaN"),
    ROBUSTNESS: (RUN, layout.MANIFEST, "a symbolic link"),
    AGGREGATE: (RUN, layout.EVALUATIONS, "bytes flipped"),
    GAITS: (RUN, layout.GAIT_PARQUET, "made to harm"),
    TESTS: (RUN, layout.ROBUSTNESS, "huge value"),
    JOIN: (SUMMARY, "meta.json", "made to harm"),
}


# The catalog of runs (`hexapod-ga runs FOLDER`) lists the tree: every file the doors read, tried
# with every kind; it is a listing, not a door that stops: exit 0, no error, nothing changed
CATALOG = "hexapod-ga runs"
CATALOG_CASES = [
    (folder, target, kind)
    for folder, target in BY_TARGET.values()
    if target.form != "place"  # the run's own files in place: the catalog reads none of them
    for kind in target.kinds
]
# cases the catalog does not yet answer as promised: (folder, file, kind) -> what it does
CATALOG_KNOWN: dict[tuple, str] = {}  # cases the catalog is known to answer wrongly: none


# -- the campaign's figure and matrix, as docs/guarantees.md gives them --------------------------
DOOR_NAMES = {
    RUN_DOOR: "run/resume",
    REPLAY: "replay",
    ROBUSTNESS: "robustness",
    AGGREGATE: "aggregate",
    GAITS: "gaits",
    TESTS: "tests' summary",
    JOIN: "join",
    CATALOG: "catalog",
}
FOLDER_NAMES = {HALF: "run stopped", RUN: "run", SUMMARY: "piece"}


def _cells() -> dict[tuple[str, str], dict[str, str]]:
    """Each file of a folder (its name), and for each door that reads or writes it the number of
    kinds it is tried with there (``w``: a file the door writes, tried as a folder in its place)."""
    cells: dict[tuple[str, str], dict[str, str]] = {}
    for (folder, target), readers in READERS.items():
        row = cells.setdefault((folder, target.name), {})
        for door, kinds in readers.items():
            count = len(target.kinds if kinds is ALL else kinds)
            row[door] = f"{count} w" if target.form == "output" else str(count)
    for folder, target, _ in CATALOG_CASES:
        row = cells[(folder, target.name)]
        row[CATALOG] = str(int(row.get(CATALOG, "0")) + 1)
    return cells


def figure() -> dict[str, int]:
    """The campaign's counts: files (of a folder, read or written there), kinds of breaking,
    doors, (file, door) pairs, cases in-process and through a command line."""
    cells = _cells()
    return {
        "files": len(cells),
        "kinds": len(KINDS),
        "doors": len({door for row in cells.values() for door in row if door != CATALOG}),
        "pairs": sum(len(row) - (CATALOG in row) for row in cells.values()),
        "cases": len(CASES),
        "subprocess": len(SUBPROCESS_CASES),
        "catalog": len(CATALOG_CASES),
        "catalog_known": len(CATALOG_KNOWN),
    }


def figure_line() -> str:
    """The campaign's figure, as docs/guarantees.md gives it."""
    n = figure()
    return (
        f"{n['files']} files × up to {n['kinds']} kinds × {n['doors']} doors ({n['pairs']} "
        f"pairs of a file and a door): **{n['cases']} cases**, each answered in one line with "
        f"exit 2 and no byte changed; {n['subprocess']} more through the doors' command lines. "
        f"The catalog (`{CATALOG}`): **{n['catalog']} cases**, each listed with exit 0, no "
        "error and no byte changed"
        + (f", but {n['catalog_known']} (below)" if n["catalog_known"] else "")
    )


def matrix_table() -> str:
    """The matrix of file × door (:func:`_cells`) as a Markdown table."""
    rows = [
        "| file | folder | " + " | ".join(DOOR_NAMES.values()) + " |",
        "|---|---|" + "---|" * len(DOOR_NAMES),
    ]
    for (folder, name), row in _cells().items():
        cells = " | ".join(row.get(door, "·") for door in DOOR_NAMES)
        rows.append(f"| {name} | {FOLDER_NAMES[folder]} | {cells} |")
    return "\n".join(rows)


def faults_line() -> str:
    """The faults' campaigns' counts (``support.write_faults``), as docs/guarantees.md has them."""
    from support import write_faults as faults

    unwritable = len(faults.UNWRITABLE) * len(faults.UNWRITABLE_FOLDERS)
    return (
        f"disk full at the k-th write for each k of a short run's {faults.SHORT_RUN_WRITES} "
        f"writes: **{faults.SHORT_RUN_WRITES} cases**; a folder that cannot be written: "
        f"**{unwritable} cases**; a run killed at random instants: "
        f"**{faults.KILL_INSTANTS} cases** in the default suite, {faults.KILL_INSTANTS_FULL} in "
        "the full campaign"
    )


def guarantees_block() -> str:
    """What docs/guarantees.md gives between its ``<!-- counted -->`` marks (a test holds it to
    this; ``cd tests && python -m support.campaign`` prints it)."""
    lines = (textwrap.fill(line + ".", 100) for line in (figure_line(), faults_line()))
    figure, faults = lines
    return "\n\n".join([figure, matrix_table(), faults])


if __name__ == "__main__":
    print(guarantees_block())
