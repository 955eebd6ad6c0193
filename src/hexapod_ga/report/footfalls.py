"""Footfall diagrams of the runs' best gaits, ``{figures}/footfall_{engine}_{fitness}_{scale}_
{strategy}_ablate-{ablate}_seed-{seed}.{pdf,png}``: legs (``robot.leg_label``) down, time across,
a bar while the foot is on the ground, coloured by tripod; the disabled leg hatched and labelled.
Drawn from the gaits summary (:mod:`hexapod_ga.report.gait_summary`)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from hexapod_ga.config import robot  # noqa: E402
from hexapod_ga.replay import gait_measures  # noqa: E402
from hexapod_ga.report import labels, output  # noqa: E402
from hexapod_ga.runfolder import layout  # noqa: E402

DISABLED_COLOUR = "#949494"
# The fitness's name in the gaits frames: `fitness` is the replayed fitness (m) in gait.parquet.
FITNESS_NAME = layout.FITNESS_NAME


def _setting(row: pd.Series) -> dict[str, str]:
    """A gaits row's setting in the keys of :func:`labels.setting_label`."""
    return {"engine": str(row["engine"]), "fitness": str(row[FITNESS_NAME])}


def footfall_stem(row: pd.Series) -> str:
    """``footfall_pybullet_paper_demo_coev_ablate-2_seed-0``: engine, fitness, scale, ..."""
    return (
        f"footfall_{row['engine']}_{row[FITNESS_NAME]}_{row['scale']}_{row['strategy']}"
        f"_ablate-{row['ablate']}_seed-{row['seed']}"
    )


def contact_matrix(contacts: pd.DataFrame) -> np.ndarray:
    """(W, 6) bool from a ``contacts.parquet`` table (leg columns ``RP`` ... ``LA``)."""
    return contacts[list(robot.LEG_NAMES)].to_numpy(dtype=bool)


# -- footfall diagrams --------------------------------------------------------------------
def footfall_bars(contacts: pd.DataFrame, dt: float) -> list[list[tuple[float, float]]]:
    """Per leg, the (start, duration) bars of the diagram: the runs on the ground (s)."""
    return gait_measures.stance_intervals(contact_matrix(contacts), dt)


def footfall_figure(row: pd.Series, contacts: pd.DataFrame) -> plt.Figure:
    """One gait's footfall diagram (see the module's table)."""
    dt = float(row["control_step"])
    bars = footfall_bars(contacts, dt)
    disabled = None if row["ablate"] == "none" else int(row["ablate"])
    duration = len(contacts) * dt
    fig, ax = plt.subplots(figsize=(8.0, 3.2), layout="constrained")
    for leg in range(robot.N_LEGS):
        y = robot.N_LEGS - 1 - leg  # leg 0 at the top
        colour = gait_measures.TRIPOD_COLOURS[gait_measures.TRIPOD_OF_LEG[leg]]
        if leg == disabled:
            colour = DISABLED_COLOUR
            ax.axhspan(y - 0.45, y + 0.45, facecolor="none", edgecolor="0.6", hatch="//", lw=0)
        ax.broken_barh(bars[leg], (y - 0.35, 0.7), facecolors=colour, edgecolor="none")
    ticks = [
        robot.leg_label(leg) + (" disabled" if leg == disabled else "")
        for leg in range(robot.N_LEGS)
    ]
    ax.set_yticks(range(robot.N_LEGS), ticks[::-1])
    ax.set_ylim(-0.6, robot.N_LEGS - 0.4)
    ax.set_xlim(0, duration)
    ax.set_xlabel("time in the evaluation window (s); bar: foot on the ground")
    ax.grid(axis="y", visible=False)
    tripod_names = [", ".join(robot.LEG_NAMES[leg] for leg in t) for t in gait_measures.TRIPODS]
    handles = [
        Patch(color=gait_measures.TRIPOD_COLOURS[i], label=f"tripod {'AB'[i]} ({tripod_names[i]})")
        for i in range(2)
    ]
    if disabled is not None:
        handles.append(Patch(facecolor=DISABLED_COLOUR, hatch="//", label="disabled leg"))
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), frameon=False)
    index = row["tripod_index"]
    index_text = f"tripod index {index:.2f}" if np.isfinite(index) else "tripod index -- (short)"
    ended = row.get("ended", "window")
    ending = "" if ended in ("window", None) or pd.isna(ended) else f"; ended early: {ended}"
    fig.suptitle(
        f"{labels.setting_label(_setting(row))}, {row['scale']}, {row['strategy']}, "
        f"{labels.condition_label(row['ablate'])}, seed {row['seed']}\n"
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
