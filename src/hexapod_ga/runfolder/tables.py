"""What a Parquet table of a run folder or a summary may hold, checked as it is read.

:func:`read_table` raises ``UnreadableRunFile`` (one line: the file, what is wrong, what to do)
before a value of the table is used: the file is a regular one (``contents.check_file``), a
Parquet table whose columns its :class:`Table` names are there, each of its kind
(:class:`Column`): whole numbers, finite numbers (empty or NaN only where allowed) in their
range, names with no path in them, flags; and numbered 0, 1, ... where the table numbers its
rows. A table may hold more columns than its ``Table`` names (later versions add some); what is
named is what the doors read.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from hexapod_ga.runfolder.atomic import UnreadableRunFile
from hexapod_ga.runfolder.contents import Name, RunPath, check_file, shown

if TYPE_CHECKING:
    import pandas as pd

# pyarrow.compute (80 ms of imports) is imported where a table is checked, not with the module:
# the robustness command reads a run's manifest through ``schemas``, which imports this module

KINDS = {
    "int": ("whole numbers", pa.types.is_integer),
    "float": ("numbers", pa.types.is_floating),
    "text": ("text", lambda t: pa.types.is_string(t) or pa.types.is_large_string(t)),
    "name": ("names", lambda t: pa.types.is_string(t) or pa.types.is_large_string(t)),
    "path": ("paths", lambda t: pa.types.is_string(t) or pa.types.is_large_string(t)),
    "bool": ("true or false", pa.types.is_boolean),
}


@dataclass(frozen=True)
class Column:
    """A column a door reads.

    Attributes:
        kind: ``int``, ``float``, ``text``, ``name`` (no path in it, :data:`NAME`), ``path``
            (a run's path, a label never opened: :class:`RunPath`) or ``bool``.
        empty: floats: an empty cell or NaN allowed (a measure a gait may not have).
        low, high: the range of a number.
        optional: the column may be absent (tables of earlier versions).
    """

    kind: str
    empty: bool = False
    low: float | None = None
    high: float | None = None
    optional: bool = False


@dataclass(frozen=True)
class Table:
    """The columns of a Parquet table that its readers use, and its numbering.

    Attributes:
        columns: each column read, by name.
        rest: the kind of every other column (a contacts table's one column per leg), if any.
        numbered: a column that numbers the rows 0, 1, ... in order; apart for each run of
            rows that share the ``within`` columns' values.
        within: the columns whose runs of rows are numbered apart.
        remedy: what to do about a broken one (``UnreadableRunFile``'s default if None).
    """

    columns: Mapping[str, Column]
    rest: Column | None = None
    numbered: str | None = None
    within: tuple[str, ...] = ()
    remedy: str | None = None

    def with_columns(self, **columns: Column) -> Table:
        """This table with more columns (a summary's rows of a run folder's table)."""
        return replace(self, columns={**self.columns, **columns})


def read_table(path: Path, table: Table, columns: list[str] | None = None) -> pd.DataFrame:
    """A Parquet table of a run folder or a summary (its ``columns``, or all), held to
    ``table``; ``UnreadableRunFile`` if it is not one hexapod_ga wrote."""
    path = Path(path)
    check_file(path, table.remedy)
    try:
        with pq.ParquetFile(path) as parquet:
            names = parquet.schema_arrow.names
            present = None if columns is None else [name for name in columns if name in names]
            arrow = parquet.read(columns=present)
    except Exception as exc:  # any reader's error on bytes it cannot decode: not a table
        raise UnreadableRunFile(path, _not_parquet(exc), table.remedy) from None
    missing = [name for name in columns or () if name not in names]
    problem = f"it has no column {missing[0]}" if missing else table_problem(arrow, table, columns)
    if problem is not None:
        raise UnreadableRunFile(path, problem, table.remedy)
    try:
        return arrow.to_pandas()
    except Exception as exc:  # its pandas metadata is not pandas's
        raise UnreadableRunFile(path, _not_parquet(exc), table.remedy) from None


def parquet_rows(path: Path, remedy: str | None = None) -> int:
    """The number of rows of a Parquet table, from its footer; ``UnreadableRunFile`` if it is not
    one."""
    path = Path(path)
    check_file(path, remedy)
    try:
        return pq.ParquetFile(path).metadata.num_rows
    except Exception as exc:  # any reader's error on bytes it cannot decode: not a table
        raise UnreadableRunFile(path, _not_parquet(exc), remedy) from None


def _not_parquet(exc: BaseException) -> str:
    text = str(exc).strip()
    first = text.splitlines()[0][:200] if text else type(exc).__name__
    return f"not a Parquet table hexapod_ga wrote ({first})"


def table_problem(arrow: pa.Table, table: Table, read: list[str] | None = None) -> str | None:
    """What is wrong with ``arrow`` as ``table`` (its columns in ``read``, or all), or None."""
    for name, column in table.columns.items():
        if read is not None and name not in read:
            continue
        if name not in arrow.column_names:
            if column.optional:
                continue
            return f"it has no column {name}"
        problem = _column_problem(arrow.column(name), column)
        if problem is not None:
            return f"its column {name} {problem}"
    if table.rest is not None:
        for name in arrow.column_names:
            if name not in table.columns:
                problem = _column_problem(arrow.column(name), table.rest)
                if problem is not None:
                    return f"its column {name} {problem}"
    if table.numbered is not None and table.numbered in arrow.column_names:
        within = [name for name in table.within if name in arrow.column_names]
        return _numbering_problem(arrow, table.numbered, within)
    return None


def _column_problem(values: pa.ChunkedArray, column: Column) -> str | None:
    import pyarrow.compute as pc

    what, is_kind = KINDS[column.kind]
    if not is_kind(values.type):
        return f"holds {values.type}, not {what}"
    empty = values.is_null()
    if column.kind == "float":
        empty = pc.or_(empty, pc.is_nan(values))
        if not column.empty and pc.any(empty).as_py():
            return f"has no number in row {_first(empty)}"
        bad = pc.invert(pc.or_(pc.is_finite(values), empty))
        if pc.any(bad).as_py():
            row = _first(bad)
            return f"holds {values[row].as_py()} in row {row}, not a finite number"
    elif pc.any(empty).as_py():
        return f"has an empty cell in row {_first(empty)}"
    return _range_problem(values, column) or _text_problem(values, column)


def _range_problem(values: pa.ChunkedArray, column: Column) -> str | None:
    import pyarrow.compute as pc

    for bound, outside in ((column.low, pc.less), (column.high, pc.greater)):
        if bound is None:
            continue
        beyond = pc.fill_null(outside(values, bound), False)
        if pc.any(beyond).as_py():
            row = _first(beyond)
            return (
                f"holds {values[row].as_py()} in row {row}, outside "
                f"[{_bound(column.low)}, {_bound(column.high)}]"
            )
    return None


def _bound(value: float | None) -> str:
    return "..." if value is None else f"{value:g}"


def _text_problem(values: pa.ChunkedArray, column: Column) -> str | None:
    import pyarrow.compute as pc

    shape = {"name": Name(), "path": RunPath()}.get(column.kind)
    if shape is None:
        return None
    for value in pc.unique(values).to_pylist():
        if not shape.ok(value):
            row = _first(pc.equal(values, value))
            return f"holds {shown(value)} in row {row}, not {shape.what}"
    return None


def _first(mask: pa.ChunkedArray) -> int:
    return int(np.flatnonzero(np.asarray(mask.to_numpy(zero_copy_only=False), dtype=bool))[0])


def _numbering_problem(arrow: pa.Table, numbered: str, within: list[str]) -> str | None:
    values = arrow.column(numbered)
    if not pa.types.is_integer(values.type):
        return f"its column {numbered} holds {values.type}, not whole numbers"
    numbers = values.to_numpy()
    rows = np.arange(len(numbers))
    starts = np.zeros(len(numbers), dtype=bool)
    starts[:1] = True
    for name in within:  # a new run of rows wherever one of the columns changes
        group = np.asarray(arrow.column(name).to_numpy(zero_copy_only=False))
        starts[1:] |= group[1:] != group[:-1]
    expected = rows - np.maximum.accumulate(np.where(starts, rows, 0))
    wrong = np.flatnonzero(numbers != expected)
    if wrong.size:
        row = int(wrong[0])
        return (
            f"its column {numbered} does not number the rows 0, 1, ... in order (row {row} "
            f"holds {numbers[row]})"
        )
    return None
