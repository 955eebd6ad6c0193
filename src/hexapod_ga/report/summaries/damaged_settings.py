"""A sweep's damaged settings, each with the summaries it is compared with (``docs/damage.md``).

A damaged setting is a summary whose ``meta.json`` has a ``damage`` entry (``leg``, ``mode``,
``at``): its runs lose that leg mid-run. Its *twin* is the summary of the same engine, fitness
and leg count without damage: the same strategies with every leg working to the end. Its
*baselines* are runs of the same robot evolved with the damaged leg disabled from the start
(``ablate`` the damaged leg): the twin's, or where it has none, those of an extra summary given
for the purpose (the window study's, whose runs have ``ablate`` 1).

=============================  ===============================================================
name                           what
=============================  ===============================================================
:func:`damage_of`              the damage of a summary as text: ``"none"``, ``"1@600"``,
                               ``"1@600:limp"`` (the analysis plan's :attr:`Study.damage`)
:func:`damage_label`           ``leg 1 (RM) locked at evaluation 600``
:func:`heading`                the setting and its damage, as a heading
:func:`figure_folder`          the folders of a damaged setting's figures: the setting's and
                               ``damage-1-locked-at-600``
:func:`damaged_settings`       every damaged setting of the summaries given, with its twin and
                               baseline (:class:`DamagedSetting`), or a user's mistake
:func:`best_at_each`           each run's best so far at an evaluation count
:func:`baseline_runs`          the summary and condition of a damaged setting's baselines
=============================  ===============================================================
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd

from hexapod_ga.config import damage as damages
from hexapod_ga.config.usage import UsageError
from hexapod_ga.report import command_line, labels
from hexapod_ga.report.summaries import recovery
from hexapod_ga.report.summaries.summary_layout import SUMMARY_FILES

NONE = damages.NONE
# finals.parquet's columns of a damaged setting's runs (docs/damage.md)
DAMAGE_COLUMNS = ("damage_at", "before_damage", "at_damage", "generation_size")

# One setting's summary: curves.parquet, finals.parquet, meta.json.
Summary = tuple[pd.DataFrame, pd.DataFrame, dict]


class DamagedSetting(NamedTuple):
    """A damaged setting's summary, its undamaged twin's and the baselines' (None: none given
    beside the twin)."""

    damaged: Summary
    twin: Summary
    baseline: Summary | None


def damage_of(meta: dict) -> str:
    """A summary's damage as text: ``"none"``, ``"1@600"`` (locked) or ``"1@600:limp"``."""
    return labels.damage_of(meta)


def damage_label(meta: dict) -> str:
    """``leg 1 (RM) locked at evaluation 600``."""
    return labels.damage_label(labels.damage_of(meta), labels.legs_of(meta))


def heading(meta: dict) -> str:
    """``PyBullet, walking fitness: leg 1 (RM) locked at evaluation 600`` (``, 8 legs`` before
    the colon for eight legs)."""
    axes = ["engine", "fitness"] + (["legs"] if labels.legs_of(meta) != labels.SIX_LEGS else [])
    return f"{labels.setting_label(meta, axes)}: {damage_label(meta)}"


def figure_folder(meta: dict) -> tuple[str, ...]:
    """The folders of a damaged setting's figures: ``("pybullet", "walking",
    "damage-1-locked-at-600")`` (``"legs-8"`` before the last for eight legs)."""
    return labels.setting_folder(meta)


def robot_of(meta: dict) -> tuple[str, str, str]:
    """What a damaged setting and its twin share: engine, fitness, leg count."""
    return (str(meta["engine"]), str(meta["fitness"]), labels.legs_of(meta))


def damaged_settings(
    summaries: Sequence[Summary], baseline: Summary | None = None
) -> list[DamagedSetting]:
    """Each damaged setting among ``summaries`` (every setting of a sweep), in their order, with
    its twin and, where ``baseline`` is of the same robot, the baseline summary.

    Raises:
        UsageError: no damaged setting; a damaged setting without its twin or whose finals lack
            :data:`DAMAGE_COLUMNS`; a ``baseline`` that is damaged or of no damaged setting's
            robot.
    """
    damaged = [s for s in summaries if damage_of(s[2]) != NONE]
    twins = {robot_of(s[2]): s for s in summaries if damage_of(s[2]) == NONE}
    if not damaged:
        settings = [labels.setting_label(meta) for _, _, meta in summaries]
        raise UsageError(
            "--meta", settings, "at least one damaged setting (a meta.json with a damage entry)"
        )
    pairs = []
    for summary in damaged:
        meta = summary[2]
        missing = [c for c in DAMAGE_COLUMNS if c not in summary[1].columns]
        if missing:
            raise UsageError(
                "--finals",
                "/".join(figure_folder(meta)),
                f"a damaged setting's finals.parquet with {', '.join(DAMAGE_COLUMNS)}; it has "
                f"no {', '.join(missing)}",
            )
        if robot_of(meta) not in twins:
            raise UsageError(
                "--meta",
                "/".join(figure_folder(meta)),
                "a damaged setting with its twin among the settings given (the same engine, "
                "fitness and leg count, no damage)",
            )
        same = baseline is not None and robot_of(baseline[2]) == robot_of(meta)
        pairs.append(DamagedSetting(summary, twins[robot_of(meta)], baseline if same else None))
    if baseline is not None and (
        damage_of(baseline[2]) != NONE or not any(p.baseline is baseline for p in pairs)
    ):
        raise UsageError(
            "--baseline",
            "/".join(labels.setting_folder(baseline[2])),
            "an undamaged summary of a damaged setting's engine, fitness and leg count",
        )
    return pairs


def read_baseline(folder: Path) -> Summary:
    """The summary in ``folder`` (its curves, finals and meta).

    Raises:
        UsageError: a file of it is missing.
    """
    paths = [Path(folder) / SUMMARY_FILES[name] for name in ("curves", "finals", "meta")]
    missing = [path.name for path in paths if not path.is_file()]
    if missing:
        raise UsageError("--baseline", folder, f"a summary folder; it has no {', '.join(missing)}")
    (summary,) = command_line.read_summaries(*([path] for path in paths))
    return summary


def best_at_each(curves: pd.DataFrame, strategy: str, ablate: str, evaluations: int) -> np.ndarray:
    """Each run's best so far at ``evaluations`` (its last curve point at or before), seeds in
    order; empty where the summary has no run of that strategy and condition."""
    chosen = curves[(curves["strategy"] == strategy) & (curves["ablate"] == ablate)]
    return np.array(
        [
            recovery.best_at(curve.sort_values("evaluations"), evaluations)
            for _, curve in chosen.groupby("seed")
        ],
        dtype=float,
    )


def baseline_runs(setting: DamagedSetting, strategy: str) -> tuple[Summary, str] | None:
    """The summary and condition of ``strategy``'s runs with the damaged leg disabled from the
    start: the twin's if it has any, else the baseline summary's, else None."""
    leg = str(setting.damaged[2]["damage"]["leg"])
    for summary in (setting.twin, setting.baseline):
        if summary is None:
            continue
        curves = summary[0]
        if ((curves["strategy"] == strategy) & (curves["ablate"] == leg)).any():
            return summary, leg
    return None
