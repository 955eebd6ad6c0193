"""A sweep in pieces: the summaries of pieces run apart, joined into those of one sweep.

A sweep too large for one sitting runs in pieces (by seeds, conditions or strategies), each in a
folder of its own, on any machine, each keeping its summaries (``snakemake ... -- summaries``).
This module joins the summaries of one setting (engine, fitness, scale) from every piece into the
summaries that one uninterrupted sweep of all their runs would have written, through the same
functions (``aggregate.summary_of``, ``robustness_runs.summary_of``,
``gait_runs.write_summary``): the tables, figures and findings drawn from them are byte for byte
those of the uninterrupted sweep.

It refuses, in one line naming what differs:

- pieces of other settings: engine, fitness, scale, budget, window, physics or control step, any
  other key of the config that decides a run's numbers (``meta.json``'s ``settings``), or a
  strategy's own settings;
- pieces made by other code (the runs' ``code_sha256``,
  ``hexapod_ga.runfolder.manifest.code_hash``; for runs that predate it, their git commit) or
  another environment (``environment.lock``);
- two pieces that hold the same run (engine, fitness, strategy, condition, seed);
- a union that is not a whole sweep: every strategy and condition with the same seeds.

Command line (what the Snakemake rule ``join`` calls), one folder per piece, each the piece's
``data/summary/{engine}/{fitness}/{scale}/``::

    python -m hexapod_ga.report.pieces --out data/summary/pybullet/walking/window \\
        pieces/a/data/summary/pybullet/walking/window pieces/b/data/summary/pybullet/walking/window
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from hexapod_ga.report.summaries import (
    aggregate,
    gait_runs,
    robustness_runs,
    run_order,
    run_set,
    shared_config,
    summary_contents,
)
from hexapod_ga.report.summaries.summary_layout import SUMMARY_FILES
from hexapod_ga.report.tables import gait_summary
from hexapod_ga.runfolder import atomic, contents, tables

ROBUSTNESS_PARTS = ("robustness_runs", "robustness_meta")
# meta.json's keys every piece of a sweep must share.
SHARED_KEYS = (*run_set.SHARED_SETTINGS, "effective_generation", "settings")


class JoinError(ValueError):
    """The pieces cannot be joined; the message says which and why, in one line."""


@dataclass(frozen=True)
class Piece:
    """One piece's summary of a setting."""

    folder: Path
    curves: pd.DataFrame
    finals: pd.DataFrame
    meta: dict[str, Any]
    gait_runs: pd.DataFrame
    contacts: dict[str, pd.DataFrame]
    robustness: robustness_runs.Summary | None


def read_piece(folder: Path, with_robustness: bool) -> Piece:
    """A piece's summary folder; JoinError naming a missing or unreadable file."""
    folder = Path(folder)
    parts = [name for name in SUMMARY_FILES if name != "gaits_parquet"]
    if not with_robustness:
        parts = [name for name in parts if name not in ROBUSTNESS_PARTS]
    for name in parts:
        place = folder / SUMMARY_FILES[name]
        if not (place.exists() or place.is_symlink()):  # a folder or a link there: broken
            raise JoinError(
                f"{place} is missing: make the piece's summaries with "
                "`snakemake ... -- summaries` in its folder"
            )
    path = {name: folder / SUMMARY_FILES[name] for name in parts}
    try:
        gaits, contacts = gait_runs.read_summary(path["gaits_runs"], path["gaits_contacts"])
        piece = Piece(
            folder=folder,
            curves=tables.read_table(path["curves"], summary_contents.CURVES),
            finals=tables.read_table(path["finals"], summary_contents.FINALS),
            meta=contents.read_json(path["meta"], summary_contents.META, summary_contents.REMAKE),
            gait_runs=gaits,
            contacts=contacts,
            robustness=(
                (
                    tables.read_table(path["robustness_runs"], summary_contents.ROBUSTNESS),
                    contents.read_json(
                        path["robustness_meta"],
                        summary_contents.ROBUSTNESS_META,
                        summary_contents.REMAKE,
                    ),
                )
                if with_robustness
                else None
            ),
        )
        check_runs_listed(piece, path)
    except atomic.UnreadableRunFile as error:  # one line: the file, what is wrong, what to do
        raise JoinError(str(error)) from None
    except (OSError, ValueError) as error:
        raise JoinError(f"{folder}: a summary file cannot be read ({error})") from error
    return piece


def check_runs_listed(piece: Piece, path: dict[str, Path]) -> None:
    """``UnreadableRunFile`` unless every table of the piece holds the runs its ``meta.json`` lists
    (the robustness rows: those its ``robustness.json`` lists), each once in finals."""
    listed = {_run_key(run)[2:] for run in piece.meta["runs"]}
    frames = [("curves", piece.curves), ("finals", piece.finals), ("gaits_runs", piece.gait_runs)]
    if piece.robustness is not None:
        tested = {_run_key(run)[2:] for run in piece.robustness[1]["runs"]}
        if tested != listed:
            raise _unlisted(path["robustness_meta"], sorted(tested ^ listed)[0], "meta.json")
        frames.append(("robustness_runs", piece.robustness[0]))
    for name, frame in frames:
        runs = zip(frame["strategy"], frame["ablate"].astype(str), frame["seed"], strict=True)
        held = {(strategy, ablate, int(seed)) for strategy, ablate, seed in runs}
        if held != listed:
            raise _unlisted(path[name], sorted(held ^ listed)[0], SUMMARY_FILES["meta"])
    if len(piece.finals) != len(listed):
        raise atomic.UnreadableRunFile(
            path["finals"], "it holds a run twice", summary_contents.REMAKE
        )


def _unlisted(path: Path, run: tuple, listing: str) -> atomic.UnreadableRunFile:
    return atomic.UnreadableRunFile(
        path,
        f"it and {listing} do not hold the same runs ({_run_text(('', '', *run))})",
        summary_contents.REMAKE,
    )


def check_pieces(pieces: Sequence[Piece]) -> None:
    """Refuse pieces that do not make one sweep (see the module's docstring)."""
    if not pieces:
        raise JoinError("no pieces given")
    first = pieces[0]
    for piece in pieces[1:]:
        for key in SHARED_KEYS:
            mine, theirs = first.meta.get(key), piece.meta.get(key)
            if mine != theirs:
                where = shared_config.first_difference(mine, theirs) if key == "settings" else None
                name = f"settings.{where}" if where else key
                raise JoinError(f"the pieces differ in {name}: {first.folder} and {piece.folder}")
        for strategy, settings in piece.meta.get("strategy_settings", {}).items():
            other = first.meta.get("strategy_settings", {}).get(strategy)
            if other is not None and other != settings:
                where = shared_config.first_difference(other, settings)
                raise JoinError(
                    f"the pieces differ in the {strategy} settings (strategy.{where}): "
                    f"{first.folder} and {piece.folder}"
                )
    _check_one_value(pieces, "code", _code_of, "were made by different code")
    _check_one_value(
        pieces,
        "environment",
        lambda run: run.get("environment_lock_sha256"),
        "were made in different environments (environment.lock)",
    )
    seen: dict[tuple, Path] = {}
    for piece in pieces:
        for run in piece.meta["runs"]:
            key = _run_key(run)
            if key in seen:
                raise JoinError(
                    f"{seen[key]} and {piece.folder} both hold the run {_run_text(key)}"
                )
            seen[key] = piece.folder
    _check_whole_sweep(seen)


def join(
    pieces: Sequence[Piece],
) -> tuple[aggregate.Summary, tuple, robustness_runs.Summary | None]:
    """The summaries of the union of the pieces' runs: the fitness summary, the gaits summary
    ``(gait_runs, contacts)`` and the robustness summary (None without one)."""
    check_pieces(pieces)
    runs = [run for piece in pieces for run in piece.meta["runs"]]
    curves = pd.concat([piece.curves for piece in pieces], ignore_index=True)
    finals = _finals_at(
        pd.concat([piece.finals for piece in pieces], ignore_index=True),
        curves,
        min(int(run["evaluations"]) for run in runs),
    )
    strategy_settings: dict[str, Any] = {}
    for piece in pieces:
        strategy_settings |= piece.meta.get("strategy_settings", {})
    shared = run_set.shared_settings(pieces[0].meta)
    summary = aggregate.summary_of(
        curves, finals, shared, pieces[0].meta["settings"], strategy_settings, runs
    )
    gaits = pd.concat([piece.gait_runs for piece in pieces], ignore_index=True)
    contacts: dict[str, pd.DataFrame] = {}
    for piece in pieces:
        contacts |= piece.contacts
    tests = None
    if all(piece.robustness is not None for piece in pieces):
        tests = _join_robustness(pieces)
    return summary, (gaits, contacts), tests


def write(folder: Path, summary, gaits_and_contacts, tests) -> None:
    """Write the joined summaries into ``folder`` (atomic, file by file), with the gaits table's
    numbers as the gaits summary step writes them."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = {name: folder / file for name, file in SUMMARY_FILES.items()}
    aggregate.write_summary(summary, path["curves"], path["finals"], path["meta"])
    gaits, contacts = gaits_and_contacts
    gait_runs.write_summary(gaits, contacts, path["gaits_runs"], path["gaits_contacts"])
    gait_summary.write_table(gaits, parquet=path["gaits_parquet"])
    if tests is not None:
        robustness_runs.write_summary(tests, path["robustness_runs"], path["robustness_meta"])


def _join_robustness(pieces: Sequence[Piece]) -> robustness_runs.Summary:
    metas = [piece.robustness[1] for piece in pieces]
    for piece, meta in zip(pieces[1:], metas[1:], strict=True):
        for key in run_set.SHARED_SETTINGS:
            if meta.get(key) != metas[0].get(key):
                raise JoinError(
                    f"the pieces' robustness summaries differ in {key}: {pieces[0].folder} and "
                    f"{piece.folder}"
                )
    rows = pd.concat([piece.robustness[0] for piece in pieces], ignore_index=True)
    ranks = [
        run_order.run_rank(s, a, seed)
        for s, a, seed in zip(rows["strategy"], rows["ablate"], rows["seed"], strict=True)
    ]
    # the runs in the canonical order, each run's rows in the order its tests ran
    rows = rows.iloc[sorted(range(len(rows)), key=lambda i: ranks[i])].reset_index(drop=True)
    shared = run_set.shared_settings(metas[0])
    runs = [run for meta in metas for run in meta["runs"]]
    return robustness_runs.summary_of(rows, shared, runs)


def _finals_at(finals: pd.DataFrame, curves: pd.DataFrame, common: int) -> pd.DataFrame:
    """The finals with ``best_fitness_common`` at the union's common evaluation count: a piece
    whose runs all went further compared them at its own count; the curve's best-so-far at the
    union's count is the best of that many evaluations (the curve has a row per effective
    generation, and every strategy's generation is a whole number of them)."""
    at = curves[curves["evaluations"] == common].set_index(["strategy", "ablate", "seed"])
    keys = list(zip(finals["strategy"], finals["ablate"], finals["seed"], strict=True))
    missing = [key for key in keys if key not in at.index]
    if missing:
        raise JoinError(
            f"the run {_run_text(('', '', *missing[0]))} has no curve point at the common "
            f"count of {common} evaluations"
        )
    return finals.assign(best_fitness_common=[float(at.loc[key, "best_so_far"]) for key in keys])


def _code_of(run: dict[str, Any]) -> str | None:
    code = run.get("code_sha256")
    if code:
        return f"code {code[:12]}"
    return f"commit {run['git_commit'][:12]}" if run.get("git_commit") else None


def _check_one_value(pieces: Sequence[Piece], what: str, value, problem: str) -> None:
    found: dict[Any, list[str]] = {}
    for piece in pieces:
        for run in piece.meta["runs"]:
            found.setdefault(value(run), []).append(str(piece.folder))
    if len(found) > 1:
        listing = "; ".join(
            f"{value or 'unknown'} in {', '.join(dict.fromkeys(folders))}"
            for value, folders in found.items()
        )
        raise JoinError(f"the pieces {problem} ({what}: {listing})")


def _run_key(run: dict[str, Any]) -> tuple:
    return (run["engine"], run["fitness"], run["strategy"], str(run["ablate"]), int(run["seed"]))


def _run_text(key: tuple) -> str:
    _, _, strategy, ablate, seed = key
    return f"{strategy}, ablate {ablate}, seed {seed}"


def _check_whole_sweep(seen: dict[tuple, Path]) -> None:
    """Every strategy and condition of the union with the same seeds, as a sweep makes them."""
    cells: dict[tuple[str, str], set[int]] = {}
    for _, _, strategy, ablate, seed in seen:
        cells.setdefault((strategy, ablate), set()).add(seed)
    strategies = {strategy for strategy, _ in cells}
    conditions = {ablate for _, ablate in cells}
    seeds = set().union(*cells.values())
    for strategy in sorted(strategies):
        for ablate in sorted(conditions):
            lacking = sorted(seeds - cells.get((strategy, ablate), set()))
            if lacking:
                raise JoinError(
                    f"the pieces do not make a whole sweep: {strategy}, ablate {ablate} lacks "
                    f"seed {lacking[0]} (join the piece that holds it)"
                )


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m hexapod_ga.report.pieces", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--out", required=True, type=Path, help="the joined summary folder")
    parser.add_argument(
        "--no-robustness",
        action="store_true",
        help="the pieces have no robustness summaries (a sweep with robustness=false)",
    )
    parser.add_argument("pieces", nargs="+", type=Path, help="each piece's summary folder")
    args = parser.parse_args(argv)
    try:
        pieces = [read_piece(folder, not args.no_robustness) for folder in args.pieces]
        summary, gaits_and_contacts, tests = join(pieces)
    except JoinError as error:
        parser.exit(2, f"{parser.prog}: error: {error}\n")
    write(args.out, summary, gaits_and_contacts, tests)
    print(
        f"joined {len(pieces)} pieces, {len(summary.finals)} runs, into {args.out} (common "
        f"evaluation count {summary.meta['common_evaluations']})"
    )


if __name__ == "__main__":
    main()
