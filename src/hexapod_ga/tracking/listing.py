"""The catalog's rows, chosen, ordered and written: a table for people, CSV and JSON for scripts.

=================  =======================================================================
name               what
=================  =======================================================================
``catalog``        every run under a root: its run folders, and its studies' summaries
``choose``         the rows a ``--where KEY=VALUE`` and ``--state S`` keep
``ordered``        sorted by keys (``--sort strategy,seed``), then in the catalog's own order
                   (``catalog_order``: by setting, then as the report orders runs)
``table``          aligned columns and one summary line per state
``csv_text``,      every field of every row
``json_text``
=================  =======================================================================
"""

from __future__ import annotations

import csv
import io
import json
import re
from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path

from hexapod_ga.config.usage import UsageError
from hexapod_ga.report.summaries.run_order import run_rank
from hexapod_ga.tracking.catalog import Entry, State, find_folders, read_run_folder
from hexapod_ga.tracking.lock_view import LockTable
from hexapod_ga.tracking.summary_runs import joined_from_pieces, summary_entries

# a run folder's strategy, condition and seed folders, at the end of its path
RUN_TAIL = re.compile(r"/[^/]+/ablate-[^/]+/seed-\d+$")
# every field of a row, in the order CSV and JSON give them
FIELDS = tuple(Entry("", State.empty).record())
# the table's columns: (heading, how a row shows it)
COLUMNS = (
    ("run", lambda e: e.path),
    ("state", lambda e: e.status),
    ("engine", lambda e: e.engine),
    ("fitness", lambda e: e.fitness),
    ("scale", lambda e: e.scale),
    ("legs", lambda e: e.legs),
    ("strategy", lambda e: e.strategy),
    ("ablate", lambda e: e.ablate),
    ("damage", lambda e: e.damage),
    ("seed", lambda e: e.seed),
    ("evaluations", lambda e: _of(e.evaluations, e.budget)),
    ("best", lambda e: _number(e.best_fitness, 3)),
    ("cpu s", lambda e: _number(e.cpu_time, 0)),
    ("wall s", lambda e: _number(e.wall_time, 0)),
    ("commit", lambda e: _commit(e.commit, e.dirty)),
    ("started", lambda e: e.started),
    ("finished", lambda e: e.finished),
)

# the table's headings that are not field names, as --where and --sort also take them
ALIASES = {"run": "path", "best": "best_fitness", "cpu": "cpu_time", "wall": "wall_time"}


def catalog(root: Path, locks: LockTable | None = None) -> list[Entry]:
    """Every run under ``root``: one entry per run folder, and per run of each study summary
    (a joined study's from its pieces), in path order."""
    root = Path(root)
    locks = LockTable() if locks is None else locks
    run_folders, summaries = find_folders(root)
    entries = [read_run_folder(folder, locks) for folder in run_folders]
    for summary in summaries:
        if not joined_from_pieces(summary):
            entries.extend(summary_entries(summary))
    return sorted(entries, key=catalog_order)


def catalog_order(entry: Entry) -> tuple:
    """The catalog's order: by the folder of a run's setting, then strategies, conditions and
    seeds in the report's order (``hexapod_ga.report.summaries.run_order``); folders outside the
    layout by path."""
    if entry.strategy is None or entry.seed is None or not RUN_TAIL.search(entry.path):
        return (entry.path, (), entry.path)
    setting = RUN_TAIL.sub("", entry.path)
    return (setting, run_rank(entry.strategy, str(entry.ablate), entry.seed), entry.path)


def choose(
    entries: Iterable[Entry], where: Sequence[str] = (), states: Sequence[str] = ()
) -> list[Entry]:
    """The entries that every ``KEY=VALUE`` of ``where`` keeps (``VALUE`` one value or several,
    comma-separated) and whose state is one of ``states`` (all if none).

    Raises:
        UsageError: a ``where`` that is not ``KEY=VALUE`` of a field, or an unknown state.
    """
    tests = []
    for condition in where:
        key, equals, value = condition.partition("=")
        key = ALIASES.get(key, key)
        if not equals or key not in FIELDS:
            raise UsageError("--where", condition, "KEY=VALUE with KEY one of " + _fields())
        tests.append((key, set(value.split(","))))
    for state in states:
        if state not in State.__members__:
            raise UsageError("--state", state, "one of " + ", ".join(State.__members__))
    return [
        entry
        for entry in entries
        if (not states or entry.state.value in states)
        and all(_shown(entry.record()[key]) in values for key, values in tests)
    ]


def ordered(entries: Sequence[Entry], keys: Sequence[str]) -> list[Entry]:
    """The entries sorted by ``keys`` (each a field; a missing value last), then by path.

    Raises:
        UsageError: a key that is not a field.
    """
    keys = [ALIASES.get(key, key) for key in keys]
    for key in keys:
        if key not in FIELDS:
            raise UsageError("--sort", key, "one of " + _fields())

    def rank(entry: Entry):
        record = entry.record()
        return [
            (record[key] is None, record[key] if record[key] is not None else 0) for key in keys
        ]

    return sorted(entries, key=lambda entry: (rank(entry), catalog_order(entry)))


def table(entries: Sequence[Entry], root: Path | None = None, what: str = "runs") -> str:
    """The rows as aligned columns (paths relative to ``root``), then a line per state."""
    rows = [[heading for heading, _ in COLUMNS]]
    for entry in entries:
        cells = [_shown(show(entry)) for _, show in COLUMNS]
        cells[0] = _relative(entry.path, root)
        rows.append(cells)
    widths = [max(len(row[i]) for row in rows) for i in range(len(COLUMNS))]
    lines = [
        "  ".join(cell.ljust(width) for cell, width in zip(row, widths, strict=True)).rstrip()
        for row in rows
    ]
    return "\n".join([*lines, "", *summary_lines(entries, what)])


def summary_lines(entries: Sequence[Entry], what: str = "runs") -> list[str]:
    """One line per state: how many runs, their evaluations, their simulation CPU seconds."""
    counts = Counter(entry.state for entry in entries)
    lines = []
    for state in State:
        of_state = [entry for entry in entries if entry.state is state]
        if not of_state:
            continue
        evaluations = sum(entry.evaluations or 0 for entry in of_state)
        cpu = sum(entry.cpu_time or 0.0 for entry in of_state)
        line = f"{state.value:<10} {counts[state]:>5} {_plural(what, counts[state])}, "
        lines.append(line + f"{evaluations:,} evaluations" + (f", {cpu:,.0f} CPU s" if cpu else ""))
    lines.append(f"{'all':<10} {len(entries):>5} {_plural(what, len(entries))}")
    return lines


def _plural(what: str, count: int) -> str:
    return what.removesuffix("s") if count == 1 else what


def csv_text(entries: Sequence[Entry]) -> str:
    """Every field of every row, a header first."""
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=FIELDS, lineterminator="\n")
    writer.writeheader()
    for entry in entries:
        writer.writerow(
            {key: "" if value is None else value for key, value in entry.record().items()}
        )
    return out.getvalue()


def json_text(entries: Sequence[Entry]) -> str:
    """A JSON list of the rows, every field of each."""
    return json.dumps([entry.record() for entry in entries], indent=1) + "\n"


def _fields() -> str:
    return ", ".join(FIELDS)


def _relative(path: str, root: Path | None) -> str:
    if root is None:
        return path
    try:
        return Path(path).relative_to(root).as_posix() or "."
    except ValueError:
        return path


def _shown(value) -> str:
    if value is None:
        return "--"
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _of(done: int | None, budget: int | None) -> str:
    if done is None:
        return "--"
    return f"{done:,}" + ("" if budget is None else f"/{budget:,}")


def _number(value: float | None, digits: int) -> str | None:
    return None if value is None else f"{value:,.{digits}f}"


def _commit(commit: str | None, dirty: bool | None) -> str | None:
    if commit is None:
        return None
    return commit[:7] + ("+dirty" if dirty else "")
