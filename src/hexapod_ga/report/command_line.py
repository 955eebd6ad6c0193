"""The command line the report steps share (``table``, ``findings``, ``figures``): the
summaries of each setting, read and put in the report's order."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from hexapod_ga.report import labels
from hexapod_ga.runfolder import atomic


def summaries_from_command_line(
    prog: str,
    description: str,
    out_help: str,
    argv: Sequence[str] | None = None,
    options: dict[str, dict[str, Any]] | None = None,
    out_flag: str = "--out",
) -> tuple[list[tuple[pd.DataFrame, pd.DataFrame, dict]], argparse.Namespace]:
    """The command line the report steps share (``table``, ``findings``, ``figures``): one
    ``--curves``, ``--finals`` and ``--meta`` file per setting, an ``--out`` (or ``out_flag``,
    such as ``--figures``: ``args.out`` either way), and a step's own
    ``options`` (flag -> ``add_argument`` keywords); returns the summaries
    (:func:`read_summaries`) and the parsed arguments. Files that do not pair up exit with one
    line (argparse's usage error, exit 2)."""
    parser = argparse.ArgumentParser(prog=prog, description=description)
    parser.add_argument("--curves", required=True, nargs="+", type=Path, help="one per setting")
    parser.add_argument("--finals", required=True, nargs="+", type=Path, help="one per setting")
    parser.add_argument("--meta", required=True, nargs="+", type=Path, help="one per setting")
    parser.add_argument(out_flag, dest="out", required=True, type=Path, help=out_help)
    for flag, keywords in (options or {}).items():
        parser.add_argument(flag, **keywords)
    args = parser.parse_args(argv)
    try:
        return read_summaries(args.curves, args.finals, args.meta), args
    except ValueError as error:
        parser.error(str(error))


def read_summaries(
    curves: Sequence[Path], finals: Sequence[Path], metas: Sequence[Path]
) -> list[tuple[pd.DataFrame, pd.DataFrame, dict]]:
    """Each setting's ``(curves, finals, meta)``: engines in :data:`labels.ENGINES` order, and
    within an engine fitnesses in :data:`labels.FITNESSES` order.

    Raises:
        ValueError: the three lists differ in length, or two summaries are of one setting
            (engine, fitness, leg count and damage).
    """
    if not len(curves) == len(finals) == len(metas):
        raise ValueError(
            f"one curves, finals and meta file per setting (engine and fitness): got "
            f"{len(curves)}, {len(finals)} and {len(metas)}"
        )
    summaries = [
        (pd.read_parquet(c), pd.read_parquet(f), atomic.read_json(m))
        for c, f, m in zip(curves, finals, metas, strict=True)
    ]
    settings = [labels.setting(meta) for _, _, meta in summaries]
    if len(set(settings)) != len(settings):
        raise ValueError(f"two summaries of one engine and fitness: {', '.join(map(str, metas))}")
    return sorted(summaries, key=lambda summary: labels.setting_rank(labels.setting(summary[2])))
