"""Every run's robustness tests read once into a setting's robustness summary
(``robustness.parquet`` and ``robustness.json``), and the fractions of fitness each run keeps;
``hexapod_ga.report.tables.robustness_summary`` makes the table,
``hexapod_ga.report.figures.robustness_figure`` the figures.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from hexapod_ga.config import damage as damages
from hexapod_ga.config.settings import SIX_LEGS
from hexapod_ga.replay import robustness_tests
from hexapod_ga.report import labels
from hexapod_ga.report.summaries import run_order, run_set
from hexapod_ga.runfolder import atomic, layout, schemas, tables

# a run in robustness.parquet: its identity but the scale (one summary is of one scale)
RUN_KEYS = [column for column in layout.IDENTITY_COLUMNS if column != "scale"]


FIGURE_STEM = "robustness"


FAMILY_LABELS = {
    robustness_tests.FINER_STEP: "finer step\n(1 ms)",
    robustness_tests.OTHER_ENGINE: "other engine",
    robustness_tests.LEG_FAILED: "a leg failed\n(median of legs)",
    robustness_tests.FRICTION: "friction\n(0.7, 1.3)",
}


# One setting's (engine and fitness) summary: the test rows and robustness.json.
Summary = tuple[pd.DataFrame, dict]


# -- the summary: every run read once -----------------------------------------------------
def summarise(
    run_dirs: Sequence[Path],
    scale: str,
    engine: str,
    fitness: str = "paper",
    legs: int = SIX_LEGS,
    damage: str = damages.NONE,
) -> Summary:
    """Every run's ``robustness.parquet`` and manifest, read once.

    Raises:
        run_set.AggregationError: a run is incomplete, untested, or disagrees with the others
            on a shared setting (``run_set.check_runs``).
        atomic.UnreadableRunFile: a run's file is unreadable, or its tests name another run.
    """
    runs = [run_set.open_run(Path(p)) for p in run_dirs]
    shared = run_set.check_runs(runs, scale, engine, fitness, legs, damage)
    frames = []
    for run in run_order.sorted_runs(runs):
        path = run.path / layout.ROBUSTNESS
        if not (path.exists() or path.is_symlink()):
            raise run_set.AggregationError(
                f"{path} is missing: run `python -m hexapod_ga.robustness {run.path}`"
            )
        frame = tables.read_table(path, schemas.ROBUSTNESS)
        keys = set(zip(*(frame[k] for k in RUN_KEYS), strict=True))
        if keys != {run.key}:
            raise atomic.UnreadableRunFile(
                path,
                f"it holds the tests of {sorted(keys)}, not of its run {run.key}",
                schemas.ROBUSTNESS_AGAIN,
            )
        frames.append(frame)
    return summary_of(
        pd.concat(frames, ignore_index=True), shared, [run_set.run_record(r) for r in runs]
    )


def summary_of(rows: pd.DataFrame, shared: dict, runs: Sequence[dict]) -> Summary:
    """The summary of runs' tests, however they were read (from run folders, :func:`summarise`,
    or from pieces' summaries, ``hexapod_ga.report.pieces``).

    Args:
        rows: every run's test rows, the runs in the canonical order (each run's own rows in the
            order its tests ran): the tests are listed in their order of first appearance.
        shared: the settings the runs share (``run_set.check_runs``).
        runs: every run's record, in any order.
    """
    order = {name: i for i, name in enumerate(dict.fromkeys(rows["test"]))}
    rows = rows.assign(_test=rows["test"].map(order))
    rows = rows.sort_values([*RUN_KEYS, "_test"], key=run_order.sort_frame_key, kind="stable").drop(
        columns="_test"
    )
    rows = rows.reset_index(drop=True)
    own = rows[rows["family"] == robustness_tests.OWN]
    reproduced = own["fitness"].to_numpy() == own["own_fitness"].to_numpy()
    meta = {
        **shared,
        "strategies": labels.ordered(rows["strategy"], labels.STRATEGIES),
        "conditions": labels.ordered(rows["ablate"], labels.CONDITIONS),
        "seeds": sorted(int(s) for s in rows["seed"].unique()),
        "families": list(robustness_tests.FAMILIES),
        "tests": list(order),
        "runs_tested": len(runs),
        "runs_reproduced": int(reproduced.sum()),
        "runs": run_order.sorted_records(runs),
    }
    return rows, meta


def write_summary(summary: Summary, parquet: Path, meta: Path) -> None:
    rows, info = summary
    for path in (parquet, meta):
        Path(path).parent.mkdir(parents=True, exist_ok=True)
    atomic.atomic_write_parquet(Path(parquet), rows)
    atomic.atomic_write_json(Path(meta), info)


def read_summaries(pairs: Sequence[tuple[Path, Path]]) -> list[Summary]:
    """Each setting's summary, PyBullet first, then the paper's fitness first; ValueError for two
    summaries of one setting."""
    summaries = [(pd.read_parquet(p), atomic.read_json(m)) for p, m in pairs]
    settings = [labels.setting(meta) for _, meta in summaries]
    if len(set(settings)) != len(settings):
        raise ValueError(f"two robustness summaries of one setting: {settings}")
    return sorted(summaries, key=lambda summary: labels.setting_rank(labels.setting(summary[1])))


# -- the numbers --------------------------------------------------------------------------
def run_fractions(rows: pd.DataFrame) -> pd.DataFrame:
    """One row per run and test family: the median fraction kept over the family's tests.

    Args:
        rows: test rows (``robustness.parquet`` of one or more runs).

    Returns:
        Columns ``engine, strategy, ablate, seed, family, fraction_kept, tests`` (how many tests
        the median is over), families in :data:`hexapod_ga.replay.robustness_tests.FAMILIES`
        order; the
        ``own settings`` row is left out.
    """
    tested = rows[rows["family"].isin(robustness_tests.FAMILIES)]
    grouped = tested.groupby([*RUN_KEYS, "family"], sort=False)["fraction_kept"]
    frame = grouped.agg(fraction_kept="median", tests="size").reset_index()
    rank = {family: i for i, family in enumerate(robustness_tests.FAMILIES)}
    frame = frame.assign(_family=frame["family"].map(rank))
    frame = frame.sort_values([*RUN_KEYS, "_family"], key=run_order.sort_frame_key, kind="stable")
    return frame.drop(columns="_family").reset_index(drop=True)
