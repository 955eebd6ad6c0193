"""``hexapod-ga runs [FOLDER]``: every run under a folder, its state and numbers at a glance.

Examples::

    hexapod-ga runs                                   # data/runs: one row per run folder
    hexapod-ga runs docs/results                      # the committed studies, from summaries
    hexapod-ga runs --where strategy=coev --state stopped,running --sort seed
    hexapod-ga runs --format csv > runs.csv           # or json, for scripts
    hexapod-ga runs . --sweep conf/sweep.yaml --config scale=smoke   # a sweep's planned runs
    hexapod-ga runs --to-mlflow                       # export to data/mlflow.db (MLflow)
    hexapod-ga runs --evolution RUN_DIR               # RUN_DIR/evolution.rrd, for rerun

It reads run folders and never writes into one nor takes its lock: a run may start or go on
while it reads (:mod:`hexapod_ga.tracking.catalog`). ``--evolution`` writes the one file it
names, beside the run's ``best.rrd``.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from pathlib import Path

from hexapod_ga.config.usage import Check, CommandParser, UsageError
from hexapod_ga.tracking import listing
from hexapod_ga.tracking.catalog import Entry, State, identity_from_path, read_run_folder
from hexapod_ga.tracking.lock_view import LockTable

PROGRAM = "hexapod-ga runs"
RUNS = Path("data/runs")
DEFAULT_MLFLOW = "sqlite:///data/mlflow.db"
FORMATS = ("table", "csv", "json")


def parser() -> CommandParser:
    """The command's options: ``--help`` is this module's docstring and their list."""
    command = CommandParser(
        PROGRAM,
        prog=PROGRAM,
        description=_plain(__doc__),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    folder = Check("a folder of run folders or of a study's summaries", Path, Path.is_dir)
    command.add_argument("folder", nargs="?", type=folder, metavar="FOLDER", help=folder.allowed)
    _listing_options(command)
    _other_outputs(command)
    return command


def _listing_options(command: CommandParser) -> None:
    """Which runs are listed, in which order, in which form."""
    command.add_argument(
        "--where",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="keep the runs whose KEY is VALUE (or one of VALUE,VALUE)",
    )
    command.add_argument(
        "--state",
        action="append",
        default=[],
        metavar="STATE",
        help="keep the runs in these states: " + ", ".join(State.__members__),
    )
    command.add_argument(
        "--sort",
        default="",
        metavar="KEY[,KEY]",
        help="sort by these fields (or the table's headings: best, cpu, wall; default: by "
        "setting, then strategies, conditions and seeds as the report orders them)",
    )
    command.add_argument(
        "--format",
        default="table",
        type=Check("one of " + ", ".join(FORMATS), str, FORMATS.__contains__),
        help="table (people), csv or json (scripts)",
    )


def _other_outputs(command: CommandParser) -> None:
    """A sweep's planned runs, the export to MLflow and a finished run's evolution."""
    command.add_argument(
        "--sweep",
        nargs="?",
        const=_default_sweep(),
        type=Path,
        metavar="CONFIG",
        help="the runs a Snakemake sweep's config plans in FOLDER (its working "
        "folder, default .), each in its state (CONFIG: conf/sweep.yaml)",
    )
    command.add_argument(
        "--config",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="the sweep's --config, as snakemake takes it",
    )
    command.add_argument(
        "--to-mlflow",
        nargs="?",
        const=DEFAULT_MLFLOW,
        metavar="URI",
        help=f"export the runs listed to MLflow (default {DEFAULT_MLFLOW})",
    )
    command.add_argument(
        "--evolution",
        type=Path,
        metavar="RUN_DIR",
        help="write RUN_DIR/evolution.rrd: a finished run's evolution, for rerun",
    )


def main(argv: Sequence[str] | None = None) -> int:
    command = parser()
    args = command.parse_args(sys.argv[1:] if argv is None else argv)
    if args.evolution is not None:
        return _evolution(command, args.evolution)
    try:
        entries, root = _entries(args)
        entries = listing.choose(entries, args.where, _states(args.state))
        entries = listing.ordered(entries, [key for key in args.sort.split(",") if key])
    except UsageError as error:
        command.refuse(error)
    if args.to_mlflow is not None:
        return _export(command, entries, args.to_mlflow)
    if args.format == "csv":
        sys.stdout.write(listing.csv_text(entries))
    elif args.format == "json":
        sys.stdout.write(listing.json_text(entries))
    else:
        what = "planned runs" if args.sweep is not None else "runs"
        print(listing.table(entries, root, what))
    return 0


def _entries(args) -> tuple[list[Entry], Path]:
    """The catalog of FOLDER, or the planned runs of a sweep in it."""
    if args.sweep is None:
        if args.config:
            raise UsageError("--config", " ".join(args.config), "a sweep's keys, with --sweep")
        root = RUNS if args.folder is None else args.folder
        # no data/runs/ yet: no run yet
        return (listing.catalog(root) if root.is_dir() else []), root
    from hexapod_ga.tracking.sweep_plan import planned_runs, sweep_config

    root = Path(".") if args.folder is None else args.folder
    locks = LockTable()
    entries = []
    for planned in planned_runs(sweep_config(args.sweep, args.config)):
        folder = root / planned
        if folder.is_dir():
            entries.append(read_run_folder(folder, locks))
        else:
            entries.append(Entry(str(folder), State.empty, **identity_from_path(folder)))
    return entries, root


def _plain(text: str) -> str:
    """A docstring as ``--help`` shows it: without reStructuredText's marks."""
    text = re.sub(r":\w+:`([^`]+)`", r"\1", text).replace("``", "")
    return text.replace("Examples::", "Examples:")


def _states(given: list[str]) -> list[str]:
    return [state for text in given for state in text.split(",") if state]


def _default_sweep() -> Path:
    from hexapod_ga.config.choices import CONF_DIR

    return CONF_DIR / "sweep.yaml"


def _export(command: CommandParser, entries: list[Entry], uri: str) -> int:
    from hexapod_ga.tracking import mlflow_export

    try:
        exported = mlflow_export.export(entries, uri)
    except mlflow_export.NoMlflow as error:
        command.refuse(UsageError("--to-mlflow", uri, str(error)))
    for line in exported:
        print(line)
    return 0


def _evolution(command: CommandParser, run_dir: Path) -> int:
    from hexapod_ga.tracking import evolution_recording

    try:
        path = evolution_recording.write_evolution(run_dir)
    except evolution_recording.NotFinished as error:
        command.refuse(UsageError("--evolution", run_dir, str(error)))
    print(f"wrote {path} (rerun {path})")
    return 0
