"""The runs of a committed study, from its summaries: a study keeps summaries, not run folders.

Each summary folder (``data/summary/{engine}/{fitness}/{scale}[/legs-N]/``, a study's or one
of its pieces') lists its runs in ``meta.json`` (``runs``: strategy, condition, seed, status,
evaluations, commit, times) and their best fitness in ``finals.parquet``. A run is listed under
the folder it ran in: ``{piece}/data/runs/...``, the piece's working folder, which keeps only
the summaries. A study joined from pieces (a folder ``pieces/`` beside its ``data/``) is listed
from its pieces, the joined summary's runs being theirs.

The summaries keep no clocks: a study's runs show no CPU or wall time here
(``benchmarks/sweep_cost.py`` reads them from the run folders).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pyarrow.parquet as pq

from hexapod_ga.config.settings import SIX_LEGS
from hexapod_ga.runfolder.atomic import UnreadableRunFile, read_json
from hexapod_ga.tracking.catalog import SUMMARY_META, Entry, State, damage_text

FINALS = "finals.parquet"  # hexapod_ga.report.summaries.summary_layout.SUMMARY_FILES["finals"]
SUMMARY = Path("data/summary")
PIECES = "pieces"
RUN_KEY = ("strategy", "ablate", "seed")


def joined_from_pieces(summary: Path) -> bool:
    """Whether a summary folder is a study's joined one, whose runs its pieces list."""
    study = working_folder(summary)
    return study is not None and (study / PIECES).is_dir()


def working_folder(summary: Path) -> Path | None:
    """The folder a summary was made in (the one holding ``data/summary/``), or None."""
    parts = Path(summary).parts
    for i in range(len(parts) - 1, 0, -1):
        if parts[i - 1 : i + 1] == SUMMARY.parts:
            return Path(*parts[: i - 1]) if i > 1 else Path(".")
    return None


def summary_entries(summary: Path) -> list[Entry]:
    """One entry per run that a summary folder's ``meta.json`` lists; an unreadable
    ``meta.json`` or ``finals.parquet`` is one entry naming it."""
    summary = Path(summary)
    try:
        meta = read_json(summary / SUMMARY_META)
        if not isinstance(meta, dict) or not isinstance(meta.get("runs"), list):
            raise UnreadableRunFile(summary / SUMMARY_META, "not a summary's meta.json: no runs")
        best = _best_fitness(summary / FINALS)
    except UnreadableRunFile as damaged:
        return [Entry(str(summary), State.unreadable, damaged.path.name)]
    folder = working_folder(summary) or summary
    return [_entry(summary, folder, meta, run, best) for run in meta["runs"]]


def _entry(summary: Path, folder: Path, meta: dict[str, Any], run: dict[str, Any], best) -> Entry:
    settings = meta.get("settings") or {}
    key = tuple(str(run.get(name)) for name in RUN_KEY)
    complete = run.get("status") == "complete"
    return Entry(
        path=str(folder / run["run"]) if run.get("run") else str(folder),
        state=State.finished if complete else State.unknown,
        detail="" if complete else f"status {run.get('status')} in its summary",
        engine=run.get("engine", meta.get("engine")),
        fitness=run.get("fitness", meta.get("fitness")),
        scale=meta.get("scale"),
        legs=int(meta.get("legs", SIX_LEGS)),
        strategy=run.get("strategy"),
        ablate=None if run.get("ablate") is None else str(run["ablate"]),
        damage=damage_text(settings.get("damage")),
        seed=None if run.get("seed") is None else int(run["seed"]),
        evaluations=run.get("evaluations"),
        total=run.get("evaluations"),
        budget=meta.get("budget"),
        best_fitness=best.get(key),
        commit=run.get("git_commit"),
        dirty=run.get("git_dirty"),
        started=run.get("started"),
        finished=run.get("finished"),
        summary=str(summary),
    )


def _best_fitness(path: Path) -> dict[tuple[str, ...], float]:
    """Each run's own best fitness in ``finals.parquet``, by (strategy, condition, seed)."""
    if not path.is_file():
        return {}
    try:
        table = pq.read_table(path, columns=[*RUN_KEY, "best_fitness"])
    except Exception as exc:  # pyarrow's errors: cut short, overwritten, other columns
        raise UnreadableRunFile(path, f"not a summary's finals ({type(exc).__name__})") from None
    columns = table.to_pydict()
    keys = zip(*(map(str, columns[name]) for name in RUN_KEY), strict=True)
    return dict(zip(keys, map(float, columns["best_fitness"]), strict=True))
