"""A run's checkpoint as data: JSON and arrays in one ``.npz``, read without running any code.

A checkpoint holds what a run resumes from: its resolved config, its counters and clocks, its best
gait so far and its strategy's state. It is one uncompressed zip written by ``numpy.savez``
(atomically): a member ``json`` (the UTF-8 bytes of one JSON document) and one member per array
(``a0``, ``a1``, ...), read with ``allow_pickle=False``, so no member can hold an object that
runs code when it is read.

The JSON document::

    {"format": "hexapod_ga checkpoint 2",
     "config": {...},             the run's resolved config, plain JSON
     "run": {...},                evaluations, best fitness, clocks, generation rows: plain JSON
     "tree": NODE}                everything else (the strategy's state, the best genome)

A NODE is a Python value: JSON's own (``null``, booleans, numbers with ``NaN`` and
``Infinity``, strings, lists), or an object tagged by ``"t"``: ``tuple``, ``dict`` (its pairs, any
keys, in order), ``list``, ``array`` (a member's name), ``scalar`` (a numpy scalar: dtype and
value), ``object`` (an instance of an allowed class, made with ``cls.__new__`` and its
``__dict__`` filled; ``items``: a dict's or list's own contents), ``class``, ``function`` (an
allowed one, looked up, never called), ``method`` (an allowed method of an object),
``random_state`` (a ``numpy.random.RandomState`` in a state) and ``ref`` (an object, dict, list
or array met before, by its ``id``).

Shared objects stay shared and cycles are kept, as pickle keeps them, so a strategy resumes
bit-identically. What a file may name is an explicit allow-list (:class:`Allowed`): the classes,
functions and methods of the strategy that wrote it (``Strategy.checkpoint_types``: CMA-ES's
``cma`` objects); anything else is refused as an unreadable file before an object is made. Making an
object calls no ``__init__``, ``__setstate__`` or ``__setattr__`` of its class.

A checkpoint of versions before this format (``checkpoint.pkl``, a pickle) is refused in one line
(:func:`refuse_old_checkpoint`): it is never unpickled.
"""

from __future__ import annotations

import importlib
import io
import json
import math
import types
import zipfile
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hexapod_ga.runfolder.atomic import UnreadableRunFile, atomic_write_bytes
from hexapod_ga.runfolder.layout import JOURNAL, OLD_CHECKPOINT

FORMAT = "hexapod_ga checkpoint 2"
JSON_MEMBER = "json"


@dataclass(frozen=True)
class Allowed:
    """What a checkpoint may name beyond plain data.

    Attributes:
        classes: ``"module:QualName"`` of classes whose instances it may hold.
        functions: ``"module:name"`` of functions it may refer to (never called on load).
        methods: ``("module:QualName", "method")`` of bound methods it may hold.
    """

    classes: frozenset[str] = frozenset()
    functions: frozenset[str] = frozenset()
    methods: frozenset[tuple[str, str]] = frozenset()

    def __or__(self, other: Allowed) -> Allowed:
        return Allowed(
            self.classes | other.classes,
            self.functions | other.functions,
            self.methods | other.methods,
        )


# Every checkpoint may hold the generator that ``cma`` samples with
RANDOM_STATE = "numpy.random.mtrand:RandomState"
NOTHING = Allowed()


@dataclass(frozen=True)
class Checkpoint:
    """A checkpoint as read: ``config`` and ``run`` are plain JSON; ``tree`` decoded."""

    config: dict[str, Any]
    run: dict[str, Any]
    tree: Any = None


def write_checkpoint(path: Path, config: dict, run: dict, tree: Any, allowed: Allowed) -> None:
    """Writes a checkpoint atomically.

    Raises:
        TypeError: ``tree`` holds a value this format cannot write, or one ``allowed`` does not
            name (a new class in a ``cma`` release: add it to the strategy's allow-list).
    """
    encoder = _Encoder(allowed)
    document = {"format": FORMAT, "config": config, "run": run, "tree": encoder.node(tree, "")}
    members = {JSON_MEMBER: np.frombuffer(json.dumps(document).encode(), dtype=np.uint8)}
    members.update(encoder.arrays)
    buffer = io.BytesIO()
    np.savez(buffer, allow_pickle=False, **members)
    atomic_write_bytes(path, buffer.getvalue())


def read_checkpoint(path: Path, allowed: Allowed | None = None) -> Checkpoint:
    """A checkpoint's config and run; its tree too when ``allowed`` is given.

    Raises:
        UnreadableRunFile: the file is not a whole checkpoint of this format, or names what
            ``allowed`` does not allow.
    """
    path = Path(path)
    if path.is_symlink():
        raise UnreadableRunFile(path, "a symbolic link, where hexapod_ga writes a file")
    try:
        with np.load(path, allow_pickle=False) as npz:
            document = json.loads(bytes(npz[JSON_MEMBER]).decode())
            _check_document(path, document)
            tree = None
            if allowed is not None:
                tree = _Decoder(path, npz, allowed).value(document["tree"])
    except UnreadableRunFile:
        raise
    except RecursionError:
        raise UnreadableRunFile(path, "nested deeper than a checkpoint of hexapod_ga") from None
    except (
        OSError,
        ValueError,
        KeyError,
        EOFError,
        TypeError,
        AttributeError,
        zipfile.BadZipFile,
    ) as exc:
        problem = f"not a checkpoint hexapod_ga wrote ({_reason(exc)})"
        raise UnreadableRunFile(path, problem) from None
    return Checkpoint(document["config"], document["run"], tree)


def refuse_old_checkpoint(run_dir: Path) -> None:
    """UnreadableRunFile if ``run_dir`` holds a checkpoint of the format before this one."""
    old = Path(run_dir) / OLD_CHECKPOINT
    if old.exists() or old.is_symlink():
        raise UnreadableRunFile(
            old,
            "a checkpoint of a version before 0.2, a pickle, which this version never loads",
            f"finish the run with the version that made it (its manifest's git.commit), or "
            f"remove {OLD_CHECKPOINT} and {JOURNAL} to start the run again",
        )


def _reason(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    return f"{type(exc).__name__}: {text}"[:200] if text else type(exc).__name__


def _check_document(path: Path, document: Any) -> None:
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise UnreadableRunFile(path, f"not a checkpoint of format {FORMAT!r}")
    for key, kind in (("config", dict), ("run", dict)):
        if not isinstance(document.get(key), kind):
            raise UnreadableRunFile(path, f"its {key} is not a JSON object")
    if "tree" not in document:
        raise UnreadableRunFile(path, "it has no tree")
    evaluations = document["run"].get("evaluations")
    if not (isinstance(evaluations, int) and not isinstance(evaluations, bool)) or evaluations < 0:
        raise UnreadableRunFile(path, f"its evaluations are {evaluations!r}, not a count")
    for clock in ("wall_time", "cpu_time"):
        value = document["run"].get(clock, 0.0)
        if not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
            raise UnreadableRunFile(path, f"its {clock} is {value!r}, not seconds")


def _name(obj: Any) -> str:
    return f"{obj.__module__}:{obj.__qualname__}"


_PLAIN = (type(None), bool, int, float, str)
# what the format writes by name: functions (numpy's dispatching ones too) and bound methods
_ROUTINES = (types.FunctionType, types.BuiltinFunctionType, types.MethodType, type(np.linalg.eigh))


@dataclass
class _Encoder:
    allowed: Allowed
    arrays: dict[str, np.ndarray] = field(default_factory=dict)
    ids: dict[int, int] = field(default_factory=dict)
    keep: list[Any] = field(default_factory=list)  # ids stay unique while encoding

    def node(self, value: Any, where: str) -> Any:
        if type(value) in _PLAIN:
            return value
        if id(value) in self.ids:
            return {"t": "ref", "id": self.ids[id(value)]}
        if type(value) is tuple:
            return {"t": "tuple", "v": [self.node(v, f"{where}[{i}]") for i, v in enumerate(value)]}
        if isinstance(value, np.generic):
            return {"t": "scalar", "dtype": value.dtype.str, "v": value.item()}
        if isinstance(value, _ROUTINES):
            return self._callable(value, where)
        if isinstance(value, type):
            if _name(value) not in self.allowed.classes:
                raise TypeError(f"checkpoint: {where} is the class {_name(value)}, not allowed")
            return {"t": "class", "name": _name(value)}
        n = self._new_id(value)
        if type(value) is np.ndarray:
            if value.dtype.hasobject:
                raise TypeError(f"checkpoint: {where} is an array of Python objects")
            name = f"a{len(self.arrays)}"
            self.arrays[name] = value
            return {"t": "array", "id": n, "name": name}
        if type(value) is dict:
            return {"t": "dict", "id": n, "v": self._pairs(value.items(), where)}
        if type(value) is list:
            return {"t": "list", "id": n, "v": [self.node(v, f"{where}[]") for v in value]}
        if type(value) is np.random.RandomState:
            return {"t": "random_state", "id": n, "state": self.node(value.get_state(), where)}
        if _name(type(value)) not in self.allowed.classes:
            raise TypeError(f"checkpoint: {where} is a {_name(type(value))}, not allowed")
        return self._object(value, n, where)

    def _new_id(self, value: Any) -> int:
        n = len(self.ids)
        self.ids[id(value)] = n
        self.keep.append(value)
        return n

    def _pairs(self, items: Iterable[tuple[Any, Any]], where: str) -> list:
        return [[self.node(k, where), self.node(v, f"{where}[{k!r}]")] for k, v in items]

    def _object(self, value: Any, n: int, where: str) -> dict:
        node: dict[str, Any] = {"t": "object", "id": n, "class": _name(type(value))}
        node["attrs"] = self._pairs(vars(value).items(), where)
        if isinstance(value, dict):
            node["items"] = self._pairs(dict.items(value), where)
        elif isinstance(value, list):
            node["items"] = [self.node(v, f"{where}[]") for v in list.__iter__(value)]
        return node

    def _callable(self, value: Any, where: str) -> dict:
        owner = getattr(value, "__self__", None)
        if owner is not None and not isinstance(owner, type):
            method = (_name(type(owner)), value.__name__)
            if method not in self.allowed.methods:
                raise TypeError(f"checkpoint: {where} is the method {method}, not allowed")
            return {"t": "method", "name": value.__name__, "of": self.node(owner, where)}
        name = f"{value.__module__}:{value.__qualname__}"
        if name not in self.allowed.functions:
            raise TypeError(f"checkpoint: {where} is the function {name}, not allowed")
        return {"t": "function", "name": name}


class _Decoder:
    """Turns nodes back into values; every node checked, UnreadableRunFile on the first bad one."""

    def __init__(self, path: Path, npz: Any, allowed: Allowed) -> None:
        self.path, self.npz, self.allowed = path, npz, allowed
        self.made: dict[int, Any] = {}

    def bad(self, what: str) -> UnreadableRunFile:
        return UnreadableRunFile(self.path, what)

    def value(self, node: Any) -> Any:
        if type(node) in _PLAIN:
            return node
        if type(node) is list:
            return [self.value(v) for v in node]
        if type(node) is not dict:
            raise self.bad(f"a node of type {type(node).__name__}")
        tag = node.get("t")
        decode = _DECODERS.get(tag) if isinstance(tag, str) else None
        if decode is None:
            raise self.bad(f"a node tagged {tag!r}, which hexapod_ga does not write")
        return decode(self, node)

    def field(self, node: dict, key: str, kind: type | tuple[type, ...]) -> Any:
        value = node.get(key)
        if not isinstance(value, kind) or isinstance(value, bool) and kind is int:
            raise self.bad(f"a {node.get('t')} node whose {key} is {value!r}")
        return value

    def keep(self, node: dict, value: Any) -> Any:
        n = self.field(node, "id", int)
        if n in self.made:
            raise self.bad(f"two values with id {n}")
        self.made[n] = value
        return value

    def pairs(self, pairs: Any) -> list[tuple[Any, Any]]:
        if type(pairs) is not list or not all(type(p) is list and len(p) == 2 for p in pairs):
            raise self.bad("a mapping that is not a list of pairs")
        return [(self.value(k), self.value(v)) for k, v in pairs]

    def ref(self, node: dict) -> Any:
        n = self.field(node, "id", int)
        if n not in self.made:
            raise self.bad(f"a reference to id {n} before it is defined")
        return self.made[n]

    def tuple_(self, node: dict) -> tuple:
        return tuple(self.value(v) for v in self.field(node, "v", list))

    def dict_(self, node: dict) -> dict:
        out = self.keep(node, {})
        for key, value in self.pairs(node.get("v")):
            out[_hashable(self, key)] = value
        return out

    def list_(self, node: dict) -> list:
        out = self.keep(node, [])
        out.extend(self.value(v) for v in self.field(node, "v", list))
        return out

    def array(self, node: dict) -> np.ndarray:
        name = self.field(node, "name", str)
        if name == JSON_MEMBER or name not in self.npz.files:
            raise self.bad(f"an array {name!r} it does not hold")
        return self.keep(node, self.npz[name])

    def scalar(self, node: dict) -> np.generic:
        dtype = np.dtype(self.field(node, "dtype", str))
        if dtype.kind not in "biuf":
            raise self.bad(f"a scalar of dtype {dtype}")
        return dtype.type(self.field(node, "v", (int, float, bool)))

    def obj(self, node: dict) -> Any:
        cls = self.lookup(self.field(node, "class", str), self.allowed.classes, "class")
        if not isinstance(cls, type):
            raise self.bad(f"a class {node['class']} that is not a class")
        out = self.keep(node, cls.__new__(cls))
        if "items" in node and isinstance(out, dict):
            dict.update(out, {_hashable(self, k): v for k, v in self.pairs(node["items"])})
        elif "items" in node and isinstance(out, list):
            list.extend(out, [self.value(v) for v in self.field(node, "items", list)])
        attrs = self.pairs(node.get("attrs"))
        if not all(type(key) is str for key, _ in attrs):
            raise self.bad(f"an attribute of {node['class']} that is not named by a string")
        vars(out).update(attrs)
        return out

    def class_(self, node: dict) -> type:
        cls = self.lookup(self.field(node, "name", str), self.allowed.classes, "class")
        if not isinstance(cls, type):
            raise self.bad(f"a class {node['name']} that is not a class")
        return cls

    def function(self, node: dict) -> Any:
        return self.lookup(self.field(node, "name", str), self.allowed.functions, "function")

    def method(self, node: dict) -> Any:
        name = self.field(node, "name", str)
        owner = self.value(node.get("of"))
        if (_name(type(owner)), name) not in self.allowed.methods:
            raise self.bad(f"a method {name} of {_name(type(owner))}, which it may not name")
        return getattr(owner, name)

    def random_state(self, node: dict) -> np.random.RandomState:
        generator = self.keep(node, np.random.RandomState())  # noqa: NPY002 (cma's sampler)
        state = self.value(node.get("state"))
        try:
            generator.set_state(state)
        except (TypeError, ValueError, IndexError) as exc:
            raise self.bad(f"a random state numpy does not take ({_reason(exc)})") from None
        return generator

    def lookup(self, name: str, allowed: frozenset[str], what: str) -> Any:
        if name not in allowed:
            raise self.bad(f"the {what} {name}, which it may not name")
        module, _, qualname = name.partition(":")
        value: Any = importlib.import_module(module)
        for part in qualname.split("."):
            value = getattr(value, part)
        return value


def _hashable(decoder: _Decoder, key: Any) -> Any:
    try:
        hash(key)
    except TypeError:
        raise decoder.bad(f"a dict key of type {type(key).__name__}") from None
    return key


_DECODERS = {
    "ref": _Decoder.ref,
    "tuple": _Decoder.tuple_,
    "dict": _Decoder.dict_,
    "list": _Decoder.list_,
    "array": _Decoder.array,
    "scalar": _Decoder.scalar,
    "object": _Decoder.obj,
    "class": _Decoder.class_,
    "function": _Decoder.function,
    "method": _Decoder.method,
    "random_state": _Decoder.random_state,
}
