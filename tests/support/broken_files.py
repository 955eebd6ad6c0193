"""One file of a run folder or a summary broken, as the tests of the doors try it.

Each kind of broken file (:data:`KINDS`) is a function of the file and of where in it to strike
(a :class:`Target`); :func:`break_file` does one to a copy. A file's symbolic link points into the
tree's ``outside/`` folder, beside the folders, so that a door writing through it changes a
byte the tests hash.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

KINDS = (
    "cut short",
    "bytes flipped",
    "wrong type",
    "NaN",
    "infinity",
    "missing",
    "huge value",
    "a folder",
    "a symbolic link",
    "made to harm",
)
# where a file hexapod_ga writes in place (not atomically) may be struck: its place only
PLACE_KINDS = ("a folder", "a symbolic link")
CLIMB = "../../../../etc"
INT64_MAX = 2**63 - 1
HARMED = "HARMED"  # the file a harmful pickle's code would make, beside the folders


@dataclass(frozen=True)
class Target:
    """A file and where each kind strikes it.

    Attributes:
        name: its path in its folder.
        form: ``json``, ``parquet``, ``journal``, ``checkpoint`` or ``place`` (a file a door
            writes in place: only its place is struck).
        number: where a number goes: a JSON key path, or a column.
        integer: a JSON key path of a whole number, or a column that numbers the rows.
        drop: the key path or column left out.
        harm: where a path that leaves the folder goes (key path or column); for JSON without
            one, the ``number``'s place is nested deeper than any reader goes.
        huge: a Parquet column and a value past its range, where ``integer`` numbers no rows.
    """

    name: str
    form: str
    number: Any = None
    integer: Any = None
    drop: Any = None
    harm: Any = None
    huge: tuple[str, float] | None = None

    @property
    def kinds(self) -> tuple[str, ...]:
        if self.form == "place":
            return PLACE_KINDS
        if self.form == "journal":  # binary records: no types, no paths
            return tuple(kind for kind in KINDS if kind not in ("wrong type", "made to harm"))
        if self.form == "parquet" and self.harm is None:
            return tuple(kind for kind in KINDS if kind != "made to harm")
        return KINDS


def break_file(path: Path, kind: str, target: Target, outside: Path) -> None:
    """Do ``kind`` to the file at ``path`` (``outside``: where a link points)."""
    if kind == "a folder":
        _remove(path)
        path.mkdir()
    elif kind == "a symbolic link":
        moved = outside / f"{path.parent.name}-{path.name}"
        shutil.move(path, moved)
        path.symlink_to(moved)
    elif kind == "cut short":
        os.truncate(path, path.stat().st_size // 2)
    elif kind == "bytes flipped":
        _flip(path, 4 if target.form == "parquet" else path.stat().st_size // 2)
    else:
        FORMS[target.form](path, kind, target, outside)


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    else:
        path.unlink()


def _flip(path: Path, at: int, width: int = 16) -> None:
    """Invert ``width`` bytes from ``at``: the first page of a Parquet table (after its magic),
    the middle of any other file."""
    data = bytearray(path.read_bytes())
    for i in range(at, min(at + width, len(data))):
        data[i] ^= 0xFF
    path.write_bytes(bytes(data))


# -- JSON ---------------------------------------------------------------------------------
def _at(document: Any, where: tuple) -> tuple[Any, Any]:
    """The container of the value at key path ``where``, and its last key."""
    for key in where[:-1]:
        document = document[key]
    return document, where[-1]


NEST = "nested deeper than any reader goes"


def _nested(depth: int = 100_000) -> str:
    return "[" * depth + "]" * depth


def _json(path: Path, kind: str, target: Target, outside: Path) -> None:
    document = json.loads(path.read_text())
    if kind == "wrong type":
        where, value = target.number, "not a number"
    elif kind in ("NaN", "infinity"):
        where, value = target.number, float("nan") if kind == "NaN" else float("inf")
    elif kind == "missing":
        container, key = _at(document, target.drop)
        del container[key]
        path.write_text(json.dumps(document, indent=2))
        return
    elif kind == "huge value":
        where, value = target.integer, 2**64
    elif target.harm is not None:
        where, value = target.harm, CLIMB
    else:  # a value nested deeper than any reader goes
        where, value = target.number, NEST
    container, key = _at(document, where)
    container[key] = value
    text = json.dumps(document, indent=2)  # NaN and Infinity as Python's writer writes them
    path.write_text(text.replace(json.dumps(NEST), _nested()))


# -- Parquet ------------------------------------------------------------------------------
def _set_row0(table: pa.Table, column: str, value: Any) -> pa.Table:
    values = table.column(column).to_pylist()
    values[0] = value
    index = table.schema.get_field_index(column)
    field = table.schema.field(column)
    return table.set_column(index, field, pa.array(values, type=field.type))


def _parquet(path: Path, kind: str, target: Target, outside: Path) -> None:
    table = pq.read_table(path)
    if kind == "wrong type":
        column = target.number
        values = [str(v) for v in table.column(column).to_pylist()]
        index = table.schema.get_field_index(column)
        table = table.set_column(index, column, pa.array(values, type=pa.large_string()))
    elif kind in ("NaN", "infinity"):
        table = _set_row0(table, target.number, np.nan if kind == "NaN" else np.inf)
    elif kind == "missing":
        table = table.drop_columns([target.drop])
    elif kind == "huge value":
        column, value = target.huge or (target.integer, INT64_MAX)
        table = _set_row0(table, column, value)
    else:  # made to harm: a name or path that leaves the folder
        table = _set_row0(table, target.harm, CLIMB)
    pq.write_table(table, path, compression="zstd")


# -- the journal: fixed-size records (hexapod_ga.runfolder.journal) -----------------------
def _journal(path: Path, kind: str, target: Target, outside: Path) -> None:
    from hexapod_ga.runfolder.journal import journal_dtype

    if kind == "missing":
        path.unlink()
        return
    records = np.fromfile(path, dtype=journal_dtype())
    field, value = {
        "NaN": ("fitness", np.nan),
        "infinity": ("fitness", np.inf),
        "huge value": ("evaluation", INT64_MAX),
    }.get(kind, ("evaluation", -1))
    records[field][0] = value  # its check left as it was: what a stray write does
    records.tofile(path)


# -- the checkpoint: a zip of a JSON member and arrays (hexapod_ga.runfolder.checkpoint) --
class Harm:
    """A pickle that runs ``touch HARMED`` when it is loaded."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def _checkpoint(path: Path, kind: str, target: Target, outside: Path) -> None:
    with zipfile.ZipFile(path) as archive:
        members = {name: archive.read(name) for name in archive.namelist()}
    document_name = next(name for name in members if name.startswith("json"))
    document = json.loads(bytes(np.load(io.BytesIO(members[document_name]))).decode())
    if kind == "made to harm":
        harm = np.array([Harm(outside.parent / HARMED)], dtype=object)
        buffer = io.BytesIO()
        np.save(buffer, harm, allow_pickle=True)
        members = {**members, "a0.npy": buffer.getvalue()}  # an object array: a pickle
    elif kind == "missing":
        del members[document_name]
    else:
        edit: dict[str, Callable[[dict], None]] = {
            "wrong type": lambda d: d.__setitem__("config", ["not", "a", "config"]),
            "NaN": lambda d: d["run"].__setitem__("wall_time", float("nan")),
            "infinity": lambda d: d["run"].__setitem__("cpu_time", float("inf")),
            "huge value": lambda d: d["run"].__setitem__("evaluations", 2**64),
        }
        edit[kind](document)
        buffer = io.BytesIO()
        np.save(buffer, np.frombuffer(json.dumps(document).encode(), dtype=np.uint8))
        members[document_name] = buffer.getvalue()
    with zipfile.ZipFile(path, "w") as archive:
        for name, data in members.items():
            archive.writestr(name, data)


FORMS = {"json": _json, "parquet": _parquet, "journal": _journal, "checkpoint": _checkpoint}
