"""What a file of a run folder or a summary may hold, checked as it is read: the file itself and
JSON (Parquet tables: ``hexapod_ga.runfolder.tables``).

A folder from elsewhere (a colleague's half-done run, a piece from a cluster node, a study's
supplement) may hold anything. The doors that read one read its files through this module and
``tables``, which raise ``UnreadableRunFile`` (one line: the file, what is wrong, what to do) before
a value of the file is used:

- the file itself (:func:`check_file`): a regular file; not a folder, not a symbolic link
  (hexapod_ga writes none, and a link may lead anywhere), not a pipe or a device;
- an archive of arrays (:func:`check_arrays`, the checkpoint's ``.npz``): every member whole (its
  CRC-32) and an array of plain values, none an object array (a pickle);
- JSON (:func:`read_json`): UTF-8 and whole, no ``NaN`` or ``Infinity`` (hexapod_ga writes
  ``null`` for no number), no number past a float's range, no whole number past 64 bits, no
  deeper nesting than Python reads; then what its :class:`Shape` says of each key it names.

A file may hold more than its ``Shape`` names (later versions add keys); what is named is what
the doors read.
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from hexapod_ga.runfolder.atomic import UnreadableRunFile

# A JSON file of hexapod_ga is a few kB (a manifest) to a few MB (a paper-scale summary's meta)
JSON_LIMIT = 64 * 2**20
INT64 = 2**63
# an identity value (engine, fitness, scale, strategy, condition) or a file stem made of them
NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,127}")


def check_file(path: Path, remedy: str | None = None) -> None:
    """``UnreadableRunFile`` unless ``path`` is a regular file (a missing one is the caller's)."""
    path = Path(path)
    try:
        mode = path.lstat().st_mode
    except FileNotFoundError:
        return
    if stat.S_ISLNK(mode):
        target = os.readlink(path)
        raise UnreadableRunFile(
            path, f"a symbolic link (to {target}), not a file hexapod_ga wrote", remedy
        )
    if stat.S_ISDIR(mode):
        raise UnreadableRunFile(path, "a folder where hexapod_ga writes a file", remedy)
    if not stat.S_ISREG(mode):
        raise UnreadableRunFile(path, "not a regular file (a pipe, a socket or a device)", remedy)


def check_arrays(path: Path, remedy: str | None = None, what: str = "an archive of arrays") -> None:
    """``UnreadableRunFile`` unless ``path`` is a whole ``.npz``: every member matches its CRC-32
    (numpy reads an array's bytes without reading to the member's end, where zip checks it) and
    is an array of plain values (an object array is a pickle: refused before a byte of it is
    unpickled). ``what``: the file as the message names it."""
    path = Path(path)
    check_file(path, remedy)
    try:
        with zipfile.ZipFile(path) as archive:
            altered = archive.testzip()
        if altered is not None:
            raise UnreadableRunFile(path, f"its member {altered} does not match its CRC-32", remedy)
        with np.load(path, allow_pickle=False) as npz:
            for name in npz.files:
                npz[name]  # ValueError for an object array, before it is unpickled
    except UnreadableRunFile:
        raise
    except (OSError, ValueError, EOFError, MemoryError, zipfile.BadZipFile) as exc:
        text = str(exc).strip().splitlines()[0][:200] if str(exc).strip() else ""
        raise UnreadableRunFile(
            path,
            f"not {what} hexapod_ga wrote ({type(exc).__name__}: {text})",
            remedy,
        ) from None


def shown(value: Any) -> str:
    """A value in a one-line message: its repr, control characters escaped, at most 60 long."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# -- JSON ---------------------------------------------------------------------------------
class _NotJson(ValueError):
    """A number or constant that the strict parse refuses: its message is the problem."""


def _constant(token: str) -> Any:
    raise _NotJson(f"{token} where a number goes (hexapod_ga writes null for no number)")


def _float(token: str) -> float:
    value = float(token)
    if not math.isfinite(value):
        raise _NotJson(f"the number {token[:40]} is past the range of a float")
    return value


def _int(token: str) -> int:
    if len(token.lstrip("-")) > 19 or not -INT64 <= int(token) < INT64:
        raise _NotJson(f"a whole number past 64 bits ({token[:40]})")
    return int(token)


def parse_json(path: Path, data: bytes) -> Any:
    """The value of JSON ``data`` read from ``path``, strictly; ``UnreadableRunFile`` if it is
    not."""
    try:
        return json.loads(
            data.decode(), parse_constant=_constant, parse_float=_float, parse_int=_int
        )
    except UnicodeDecodeError:
        raise UnreadableRunFile(path, "not text, so not the JSON hexapod_ga wrote") from None
    except _NotJson as exc:
        raise UnreadableRunFile(path, str(exc)) from None
    except json.JSONDecodeError as exc:
        raise UnreadableRunFile(
            path,
            f"not valid JSON, cut short or overwritten: {exc.msg}: line {exc.lineno} column "
            f"{exc.colno}",
        ) from None
    except RecursionError:
        raise UnreadableRunFile(path, "nested deeper than any JSON hexapod_ga writes") from None


def read_json(path: Path, shape: Shape | None = None, remedy: str | None = None) -> Any:
    """A JSON file of a run folder or a summary, checked (the module's docstring) and held to
    ``shape``; ``UnreadableRunFile`` if it is not what hexapod_ga wrote."""
    path = Path(path)
    check_file(path, remedy)
    size = path.stat().st_size
    if size > JSON_LIMIT:
        raise UnreadableRunFile(
            path, f"{size} bytes, more than any JSON file hexapod_ga writes", remedy
        )
    try:
        value = parse_json(path, path.read_bytes())
    except UnreadableRunFile as exc:
        raise UnreadableRunFile(path, exc.problem, remedy) from None
    return value if shape is None else hold(path, value, shape, remedy)


def hold(path: Path, value: Any, shape: Shape, remedy: str | None = None) -> Any:
    """``value`` (read from ``path``) if it is what ``shape`` says; ``UnreadableRunFile`` if not."""
    problem = shape.problem(value, "")
    if problem is not None:
        raise UnreadableRunFile(path, problem, remedy)
    return value


class Shape:
    """What a JSON value must be: :meth:`problem` says how it is not, or None."""

    what = "a value"

    def ok(self, value: Any) -> bool:
        return True

    def problem(self, value: Any, where: str) -> str | None:
        return None if self.ok(value) else self.not_it(value, where)

    def not_it(self, value: Any, where: str) -> str:
        return f"{where or 'its top'} is {shown(value)}, not {self.what}"


class Number(Shape):
    what = "a number"

    def ok(self, value: Any) -> bool:
        return isinstance(value, int | float) and not isinstance(value, bool)


class Integer(Shape):
    def __init__(self, minimum: int = 0) -> None:
        self.minimum = minimum
        self.what = f"a whole number >= {minimum}"

    def ok(self, value: Any) -> bool:
        return isinstance(value, int) and not isinstance(value, bool) and value >= self.minimum


class Text(Shape):
    what = "text"

    def ok(self, value: Any) -> bool:
        return isinstance(value, str)


class Name(Shape):
    what = "a name (letters, digits, _ . -; no path)"

    def ok(self, value: Any) -> bool:
        return isinstance(value, str) and NAME.fullmatch(value) is not None


class RunPath(Shape):
    """A run folder's path as a summary records it: a label of the run, never opened (the
    report's file names are made of :class:`Name` values only), so any path, on one line."""

    what = "a folder's path (printable text on one line)"

    def ok(self, value: Any) -> bool:
        return isinstance(value, str) and bool(value) and value.isprintable()


class Flag(Shape):
    what = "true or false"

    def ok(self, value: Any) -> bool:
        return isinstance(value, bool)


class OneOf(Shape):
    def __init__(self, *values: Any) -> None:
        self.values = values
        self.what = "one of " + ", ".join(map(str, values))

    def ok(self, value: Any) -> bool:
        return isinstance(value, str | int) and value in self.values


class Maybe(Shape):
    """``shape`` or null; as a key of :class:`Fields`, the key may also be absent."""

    def __init__(self, shape: Shape) -> None:
        self.shape = shape

    def problem(self, value: Any, where: str) -> str | None:
        return None if value is None else self.shape.problem(value, where)


class ListOf(Shape):
    def __init__(self, item: Shape, length: int | None = None) -> None:
        self.item, self.length = item, length
        self.what = "a list" if length is None else f"a list of {length}"

    def problem(self, value: Any, where: str) -> str | None:
        if not isinstance(value, list) or self.length not in (None, len(value)):
            return self.not_it(value, where)
        for i, item in enumerate(value):
            problem = self.item.problem(item, f"{where}[{i}]")
            if problem is not None:
                return problem
        return None


class Fields(Shape):
    """A JSON object with these keys (more are allowed); a :class:`Maybe` key may be absent."""

    what = "an object"

    def __init__(self, fields: Mapping[str, Shape]) -> None:
        self.fields = dict(fields)

    def problem(self, value: Any, where: str) -> str | None:
        if not isinstance(value, dict):
            return self.not_it(value, where)
        for key, shape in self.fields.items():
            at = f"{where}.{key}" if where else key
            if key not in value:
                if isinstance(shape, Maybe):
                    continue
                return f"it has no {at}"
            problem = shape.problem(value[key], at)
            if problem is not None:
                return problem
        return None
