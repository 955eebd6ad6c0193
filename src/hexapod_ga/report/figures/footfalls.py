"""Footfall diagrams of the runs' best gaits, ``{figures}/footfall_{engine}_{fitness}_{scale}_
{strategy}_ablate-{ablate}_seed-{seed}.{pdf,png}``: legs (``robot.leg_label``) down, time across,
a bar while the foot is on the ground, coloured by the alternating gait's set (the tripods on six
legs); the disabled leg, and a leg that failed mid-run (whose run's best gait is simulated with it
failed), hatched and labelled. A robot other than the six-legged Mantis adds ``_legs-N`` to the
name, a damaged run ``_damage-1-locked-at-600`` after its condition.
Drawn from the gaits summary (:mod:`hexapod_ga.report.tables.gait_summary`)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hexapod_ga.config import damage as damages
from hexapod_ga.config import robot
from hexapod_ga.replay import gait_measures
from hexapod_ga.report import labels, output
from hexapod_ga.report.summaries.gait_runs import FITNESS_NAME, footfall_stem

if TYPE_CHECKING:
    import matplotlib.pyplot as plt

DISABLED_COLOUR = "#949494"
# The fitness's name in the gaits frames: `fitness` is the replayed fitness (m) in gait.parquet.


def _setting(row: pd.Series) -> dict[str, str]:
    """A gaits row's setting in the keys of :func:`labels.setting_label`."""
    return {
        "engine": str(row["engine"]),
        "fitness": str(row[FITNESS_NAME]),
        "legs": labels.legs_of(row),
        "damage": labels.damage_of(row),
    }


def contact_legs(contacts: pd.DataFrame) -> robot.Mantis:
    """The robot of a ``contacts.parquet`` table: one bool column per leg after step and time."""
    return robot.mantis(len([c for c in contacts.columns if c not in ("step", "time", "run")]))


def contact_matrix(contacts: pd.DataFrame) -> np.ndarray:
    """(W, N) bool from a ``contacts.parquet`` table (leg columns ``RP`` ... ``LA``)."""
    return contacts[list(contact_legs(contacts).leg_names)].to_numpy(dtype=bool)


# -- footfall diagrams --------------------------------------------------------------------
def footfall_bars(contacts: pd.DataFrame, dt: float) -> list[list[tuple[float, float]]]:
    """Per leg, the (start, duration) bars of the diagram: the runs on the ground (s)."""
    return gait_measures.stance_intervals(contact_matrix(contacts), dt)


def out_legs(row: pd.Series) -> dict[int, str]:
    """The legs of a gaits row that do not walk, and why: ``{2: "disabled"}`` for the condition's
    disabled leg, ``{1: "failed"}`` for a leg that failed mid-run (the row's ``damage``: its best
    gait is simulated with it failed)."""
    out = {} if row["ablate"] == "none" else {int(row["ablate"]): "disabled"}
    failing = damages.parse(labels.damage_of(row))
    if failing is not None:
        out[failing.leg] = "failed"
    return out


def condition_text(row: pd.Series, legs: int) -> str:
    """The title's condition: ``"leg 2 (RA) disabled, "``; ``"all legs working, "`` only for a run
    whose legs all work to its end (a damaged run's leg fails: its damage is named instead)."""
    if row["ablate"] == "none" and labels.damage_of(row) != damages.NONE:
        return ""
    return f"{labels.condition_label(row['ablate'], legs)}, "


def footfall_figure(row: pd.Series, contacts: pd.DataFrame) -> plt.Figure:
    """One gait's footfall diagram (see the module's table)."""
    dt = float(row["control_step"])
    bars = footfall_bars(contacts, dt)
    out = out_legs(row)
    duration = len(contacts) * dt
    mantis = contact_legs(contacts)
    legs = mantis.legs
    in_set = gait_measures.set_of_leg(legs)
    from matplotlib.patches import Patch

    # six legs keep the figure's size; each further leg pair adds its rows' height
    fig, ax = output.pyplot().subplots(figsize=(8.0, 3.2 + 0.4 * (legs - 6)), layout="constrained")
    for leg in range(legs):
        y = legs - 1 - leg  # leg 0 at the top
        colour = gait_measures.SET_COLOURS[in_set[leg]]
        if leg in out:
            colour = DISABLED_COLOUR
            ax.axhspan(y - 0.45, y + 0.45, facecolor="none", edgecolor="0.6", hatch="//", lw=0)
        ax.broken_barh(bars[leg], (y - 0.35, 0.7), facecolors=colour, edgecolor="none")
    ticks = [mantis.leg_label(leg) + (f" {out[leg]}" if leg in out else "") for leg in range(legs)]
    ax.set_yticks(range(legs), ticks[::-1])
    ax.set_ylim(-0.6, legs - 0.4)
    ax.set_xlim(0, duration)
    ax.set_xlabel("time in the evaluation window (s); bar: foot on the ground")
    ax.grid(axis="y", visible=False)
    set_names = [", ".join(mantis.leg_names[leg] for leg in s) for s in mantis.alternating_sets]
    noun = "tripod" if legs == robot.SIX_LEGS else "set"
    handles = [
        Patch(color=gait_measures.SET_COLOURS[i], label=f"{noun} {'AB'[i]} ({set_names[i]})")
        for i in range(2)
    ]
    for why in dict.fromkeys(out.values()):  # "disabled", "failed": one entry each
        handles.append(Patch(facecolor=DISABLED_COLOUR, hatch="//", label=f"{why} leg"))
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), frameon=False)
    index = row[gait_measures.ALTERNATION_COLUMN]
    name = "tripod index" if legs == robot.SIX_LEGS else "alternation index"
    index_text = f"{name} {index:.2f}" if np.isfinite(index) else f"{name} -- (short)"
    ended = row.get("ended", "window")
    ending = "" if ended in ("window", None) or pd.isna(ended) else f"; ended early: {ended}"
    fig.suptitle(
        f"{labels.setting_label(_setting(row))}, {row['scale']}, {row['strategy']}, "
        f"{condition_text(row, legs)}seed {row['seed']}\n"
        f"fitness {row['fitness']:.2f} m, {index_text}, duty factor "
        f"{row['mean_duty_factor']:.2f}{ending}",
        fontsize="medium",
        x=0.01,
        ha="left",
    )
    return fig


def write_footfall_figures(
    frame: pd.DataFrame, contacts: dict[str, pd.DataFrame], out: Path | str
) -> list[Path]:
    """Every run's footfall diagram into ``out`` (atomic writes); return the files."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for _, row in frame.iterrows():
        stem = footfall_stem(row)
        fig = footfall_figure(row, contacts[stem])
        written += output.save_figure(fig, out, stem)
    return written
