"""The gaits summary's input: every replayed run's ``gait.parquet`` and ``contacts.parquet``, read
once, and the summary of a setting written and read back
(:mod:`hexapod_ga.report.tables.gait_summary` makes the table)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from hexapod_ga.config import damage as damages
from hexapod_ga.report import labels
from hexapod_ga.report.summaries import run_order, summary_contents
from hexapod_ga.runfolder import atomic, layout, schemas, tables
from hexapod_ga.runfolder.occupancy import read_manifest

# What `python -m hexapod_ga.replay` writes in each run folder
GAIT, CONTACTS = layout.GAIT_PARQUET, layout.CONTACTS
FITNESS_NAME = layout.FITNESS_NAME

# gait.parquet written before replays named their engine is PyBullet's, the only engine then;
# a run from before the fitness group was scored by the paper's fitness, the only one then.
DEFAULT_ENGINE = "pybullet"
DEFAULT_FITNESS = "paper"


def read_runs(run_dirs: Sequence[Path | str]) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    """Every run's gait row (one frame) and contacts (by run key ``footfall_...`` stem)."""
    rows: list[pd.DataFrame] = []
    contacts: dict[str, pd.DataFrame] = {}
    for run_dir in map(Path, run_dirs):
        for name in (GAIT, CONTACTS):
            if not ((run_dir / name).exists() or (run_dir / name).is_symlink()):
                raise FileNotFoundError(
                    f"{run_dir / name} is missing: run `python -m hexapod_ga.replay {run_dir}`"
                )
        row = _with_engine(tables.read_table(run_dir / GAIT, schemas.GAIT))
        if FITNESS_NAME not in row:
            row.insert(1, FITNESS_NAME, _fitness_of_run(run_dir))
        row["run_dir"] = str(run_dir)
        stem = footfall_stem(row.iloc[0])
        if stem in contacts:
            same = next(str(r.loc[0, "run_dir"]) for r in rows if footfall_stem(r.iloc[0]) == stem)
            raise ValueError(f"{run_dir} and {same} are the same run ({stem})")
        rows.append(row)
        contacts[stem] = tables.read_table(run_dir / CONTACTS, schemas.CONTACTS)
    if not rows:
        raise ValueError("no run folders given")
    frame = pd.concat(rows, ignore_index=True)
    frame["ablate"] = frame["ablate"].astype(str)
    return frame, contacts


def _with_engine(frame: pd.DataFrame) -> pd.DataFrame:
    if "engine" not in frame:
        frame.insert(0, "engine", DEFAULT_ENGINE)
    return frame


def _fitness_of_run(run_dir: Path) -> str:
    """The run's fitness name, from its manifest's resolved config (the paper's if it has none)."""
    manifest = read_manifest(run_dir, schemas.FITNESS_OF_RUN)  # what it reads of it
    if manifest is None:
        return DEFAULT_FITNESS
    fitness = manifest["config"].get("fitness") or {}
    return str(fitness.get("name") or DEFAULT_FITNESS)


# a frame without `legs` is six-legged, one without `damage` undamaged
SETTING_COLUMNS = ("engine", FITNESS_NAME, "legs", "damage")


def legs_column(frame: pd.DataFrame) -> pd.Series:
    """Each row's leg count, as a setting names it (``"6"`` where the frame names none)."""
    if "legs" not in frame:
        return pd.Series(labels.SIX_LEGS, index=frame.index)
    return frame["legs"].map(lambda legs: labels.legs_of({"legs": legs}))


def damage_column(frame: pd.DataFrame) -> pd.Series:
    """Each row's damage, as a setting names it (``"none"`` where the frame names none)."""
    if "damage" not in frame:
        return pd.Series(labels.AXIS_DEFAULTS["damage"], index=frame.index)
    return frame["damage"].fillna(labels.AXIS_DEFAULTS["damage"]).astype(str)


def setting_columns(frame: pd.DataFrame) -> list[pd.Series]:
    """Each row's setting, axis by axis (``labels.SETTING_AXES``)."""
    return [
        frame["engine"].astype(str),
        frame[FITNESS_NAME].astype(str),
        legs_column(frame),
        damage_column(frame),
    ]


def settings_of(frame: pd.DataFrame) -> list[tuple[str, ...]]:
    """The (engine, fitness, legs, damage) of a frame, PyBullet first, then the paper's fitness
    first, then by leg count, then no damage first."""
    return sorted(set(zip(*setting_columns(frame), strict=True)), key=labels.setting_rank)


def rows_of_setting(frame: pd.DataFrame, setting: tuple[str, ...]) -> pd.DataFrame:
    """The rows of one setting (as :func:`settings_of` names it)."""
    chosen = np.logical_and.reduce(
        [values == value for values, value in zip(setting_columns(frame), setting, strict=True)]
    )
    return frame[chosen]


def in_run_order(frame: pd.DataFrame) -> pd.DataFrame:
    """The gait rows in the canonical order (setting, then ``run_order.run_rank``), however
    they were read: what is computed from them does not depend on the order of the pieces or
    run folders they came from (a mean's last bits depend on the order of its sum)."""

    def rank(row: pd.Series) -> tuple:
        setting = (
            str(row["engine"]),
            str(row[FITNESS_NAME]),
            labels.legs_of(row),
            labels.damage_of(row),
        )
        return labels.setting_rank(setting), run_order.run_rank(
            row["strategy"], row["ablate"], row["seed"]
        )

    order = sorted(range(len(frame)), key=lambda i: rank(frame.iloc[i]))
    return frame.iloc[order].reset_index(drop=True)


def write_summary(
    frame: pd.DataFrame, contacts: dict[str, pd.DataFrame], gaits_path: Path, contacts_path: Path
) -> None:
    """The gaits summary of a scale: one row per run, and every run's contacts in one table,
    the runs in the canonical order (``in_run_order``), however they were read."""
    frame = in_run_order(frame)
    atomic.atomic_write_parquet(Path(gaits_path), frame)
    stems = [footfall_stem(row) for _, row in frame.iterrows()]
    long = pd.concat([contacts[stem].assign(run=stem) for stem in stems], ignore_index=True)
    atomic.atomic_write_parquet(Path(contacts_path), long)


def read_summary(
    gaits_path: Path | str, contacts_path: Path | str
) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    """What ``write_summary`` wrote, as ``read_runs`` returns it."""
    frame = _with_engine(tables.read_table(gaits_path, summary_contents.GAIT_RUNS))
    if FITNESS_NAME not in frame:  # a summary from before the fitness group: the paper's
        frame.insert(1, FITNESS_NAME, DEFAULT_FITNESS)
    frame["ablate"] = frame["ablate"].astype(str)
    long = tables.read_table(contacts_path, summary_contents.CONTACTS)
    contacts = {
        stem: table.drop(columns="run").reset_index(drop=True)
        for stem, table in long.groupby("run", sort=False)
    }
    return frame, contacts


def read_summaries(
    pairs: Sequence[Sequence[Path | str]],
) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    """Several gaits summaries (e.g. one per setting), as one: ``(GAITS, CONTACTS)`` pairs."""
    frames, contacts = [], {}
    for gaits_path, contacts_path in pairs:
        frame, more = read_summary(gaits_path, contacts_path)
        repeated = sorted(set(contacts) & set(more))
        if repeated:
            raise ValueError(f"{gaits_path} repeats runs read before, e.g. {repeated[0]}")
        frames.append(frame)
        contacts.update(more)
    if not frames:
        raise ValueError("no gaits summaries given")
    return pd.concat(frames, ignore_index=True), contacts


# the fitness's column in the gaits tables


def footfall_stem(row: pd.Series) -> str:
    """``footfall_pybullet_paper_demo_coev_ablate-2_seed-0``: engine, fitness, scale, ...;
    ``footfall_pybullet_paper_demo_legs-8_coev_ablate-2_seed-0`` on eight legs,
    ``..._ablate-none_damage-1-locked-at-600_seed-0`` for a damaged run."""
    legs = labels.legs_of(row)
    robot_part = "" if legs == labels.SIX_LEGS else f"_legs-{legs}"
    failing = damages.parse(labels.damage_of(row))
    damage_part = "" if failing is None else "_" + failing.folder.lstrip("/")
    return (
        f"footfall_{row['engine']}_{row[FITNESS_NAME]}_{row['scale']}{robot_part}_{row['strategy']}"
        f"_ablate-{row['ablate']}{damage_part}_seed-{row['seed']}"
    )
