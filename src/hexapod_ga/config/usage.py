"""A user's mistake, said in one line at every command: ``PROGRAM: error: KEY=VALUE is not
allowed: WHAT IS``, on stderr, and exit code 2, before anything is written.

Every command of the project (the run, the replay, the robustness tests, the demo check, the
benchmarks, the report's steps and the Snakemake sweep's checks) refuses through this module:

==================  ==========================================================================
name                what
==================  ==========================================================================
``UsageError``      a key, the value given and what is allowed; its text is the line's tail
``refuse``          print ``PROGRAM: error: ...`` and exit with ``USAGE_ERROR`` (2)
``shown``           a value as it is typed on a command line: ``[1,2]``, ``huge``
``CommandParser``   argparse, whose every mistake is a ``UsageError``
``integer``, ...    argparse types that say what they allow: ``integer``, ``number``,
                    ``one_of``
==================  ==========================================================================
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

USAGE_ERROR = 2


def shown(value: Any) -> str:
    """A value as it is written on a command line: ``[none,7]``, ``huge``, ``""`` for None."""
    if isinstance(value, list | tuple):
        return f"[{','.join(map(shown, value))}]"
    if isinstance(value, dict):
        return "{" + ",".join(f"{k}: {shown(v)}" for k, v in value.items()) + "}"
    return "" if value is None else str(value)


class UsageError(ValueError):
    """A value a user gave that is not allowed.

    Args:
        key: the key or option, as the user wrote it (``seed``, ``--random``, ``RUN_DIR``).
        value: the value given (shown as typed: a list as ``[1,2]``).
        allowed: what is allowed, or why the value is not (``an integer >= 0``).
    """

    def __init__(self, key: str, value: Any, allowed: str) -> None:
        self.key, self.value, self.allowed = key, value, allowed
        super().__init__(f"{key}={shown(value)} is not allowed: {allowed}")


def refuse(program: str, error: UsageError | str) -> NoReturn:
    """The one line of a user's mistake on stderr, then exit code 2."""
    print(f"{program}: error: {error}", file=sys.stderr, flush=True)
    sys.exit(USAGE_ERROR)


# -- argparse ---------------------------------------------------------------------------------
class BadValue(argparse.ArgumentTypeError):
    """An argparse type's refusal: the text given and what is allowed."""

    def __init__(self, text: str, allowed: str) -> None:
        self.text, self.allowed = text, allowed
        super().__init__(allowed)


class Check:
    """An argparse ``type=``: converts the text, or raises ``BadValue`` saying what is allowed."""

    def __init__(
        self, allowed: str, convert: Callable[[str], Any], ok: Callable[[Any], bool] = bool
    ) -> None:
        self.allowed, self.convert, self.ok = allowed, convert, ok
        self.__name__ = allowed  # argparse names a type by its __name__ in some messages

    def __call__(self, text: str) -> Any:
        try:
            value = self.convert(text)
        except (TypeError, ValueError):
            raise BadValue(text, self.allowed) from None
        if not self.ok(value):
            raise BadValue(text, self.allowed)
        return value


def integer(minimum: int = 0) -> Check:
    """An integer >= ``minimum``."""
    return Check(f"an integer >= {minimum}", int, lambda value: value >= minimum)


def number(above: float = 0.0, unit: str = "") -> Check:
    """A finite number > ``above``, e.g. a window in seconds."""
    allowed = f"a number > {above:g}" + (f" {unit}" if unit else "")
    return Check(allowed, float, lambda value: above < value < float("inf"))


def one_of(choices: Sequence[str]) -> Check:
    """One of ``choices``."""
    return Check("one of " + ", ".join(choices), str, lambda value: value in choices)


class CommandParser(argparse.ArgumentParser):
    """argparse, with every mistake on one line: ``PROGRAM: error: KEY=VALUE is not allowed: ...``.

    Args:
        program: the name in the error line (``hexapod_ga.replay``, ``throughput.py``).
        **kwargs: ``argparse.ArgumentParser``'s (``prog`` is the usage line's name).
    """

    def __init__(self, program: str, **kwargs: Any) -> None:
        super().__init__(exit_on_error=False, **kwargs)
        self.program = program

    def refuse(self, error: UsageError | str) -> NoReturn:
        refuse(self.program, error)

    def parse_args(self, args=None, namespace=None):  # type: ignore[override]
        try:
            parsed, extra = self.parse_known_args(args, namespace)
        except argparse.ArgumentError as error:
            self.refuse(self._explain(error))
        if extra:
            self.refuse(UsageError("argument", extra[0], self._expected()))
        return parsed

    def error(self, message: str) -> NoReturn:  # type: ignore[override]
        """argparse's own refusals that raise no ArgumentError: a required argument missing."""
        required = "the following arguments are required: "
        if message.startswith(required):
            action = self._action(message.removeprefix(required).split(", ")[0])
            if action is not None:
                self.refuse(
                    UsageError(self._key(action), "", f"{self._allowed(action)} (required)")
                )
        self.refuse(UsageError("argument", "", message))

    def _explain(self, error: argparse.ArgumentError) -> UsageError:
        action = self._action(error.argument_name or "")
        bad = error.__context__
        if action is None:
            return UsageError("argument", "", error.message)
        if isinstance(bad, BadValue):
            return UsageError(self._key(action), bad.text, bad.allowed)
        return UsageError(self._key(action), "", f"{self._allowed(action)} ({error.message})")

    def _action(self, name: str) -> argparse.Action | None:
        for action in self._actions:
            names = {*action.option_strings, action.dest, str(action.metavar)}
            if name in names or set(name.split("/")) & names:
                return action
        return None

    @staticmethod
    def _key(action: argparse.Action) -> str:
        if action.option_strings:
            return max(action.option_strings, key=len)
        return str(action.metavar or action.dest.upper())

    @staticmethod
    def _allowed(action: argparse.Action) -> str:
        if isinstance(action.type, Check):
            return action.type.allowed
        return action.help or "a value"

    def _expected(self) -> str:
        options = [self._key(a) for a in self._actions if a.option_strings and a.dest != "help"]
        positionals = [self._key(a) for a in self._actions if not a.option_strings]
        takes = []
        if positionals:
            takes.append(" ".join(positionals))
        if options:
            takes.append("the options " + ", ".join(options))
        return f"it takes {' and '.join(takes) or 'no arguments'} (--help says what each does)"
