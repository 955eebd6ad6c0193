"""Gaits of the runs' best gaits: footfall diagrams, ``gaits.tex`` and ``gaits.parquet``.

Reads only what ``python -m hexapod_ga.replay`` leaves in each run folder: ``gait.parquet`` (the
run's wildcards, engine first, and its gait's measures, ``hexapod_ga.replay.gait_measures``) and
``contacts.parquet`` (its foot contacts per control step); nothing is simulated here. The run's
fitness (Hydra's ``fitness.name``) is ``gait.parquet``'s ``fitness_name`` where it has one, else
the run's ``manifest.json``'s; its column is ``fitness_name`` because ``gait.parquet``'s
``fitness`` is the replayed fitness in metres. Runs of several settings (engines, fitnesses) may
be read together: the table then has one block of rows per setting.

The fall measures (``airborne_fraction``, ``max_tilt_deg``, ``fell``) are tabulated where
``gait.parquet`` has them (replays of this version on; empty cells for older replays).

========================================================  ======================================
output                                                    what
========================================================  ======================================
``{figures}/footfall_{engine}_{fitness}_{scale}_          per run: legs (``robot.leg_label``)
{strategy}_ablate-{ablate}_seed-{seed}.{pdf,png}``        down, time across, a bar while the foot
                                                          is on the ground, coloured by tripod;
                                                          the disabled leg hatched and labelled
``--table`` (``gaits.tex``)                               booktabs: one row per condition (per
                                                          setting), per strategy the tripod
                                                          index, mean duty factor and stride
                                                          frequency, mean +- s.d. over seeds;
                                                          below, likewise, the airborne
                                                          fraction, the largest tilt and how
                                                          many seeds' best gaits fell
``--parquet`` (``gaits.parquet``)                         the table's numbers: one row per
                                                          engine, fitness, condition and
                                                          strategy,
                                                          ``{measure}_mean``, ``_sd`` (ddof 1),
                                                          ``_n``
========================================================  ======================================

Command line (for a Snakemake rule)::

    python -m hexapod_ga.report.gait_summary --runs data/runs/pybullet/paper/demo/*/ablate-*/seed-* \\
        --figures reports/figures/gaits --table reports/gaits.tex \\
        --parquet data/summary/pybullet/paper/demo/gaits.parquet

``--runs-file FILE`` reads the run folders from a file instead, one a line; ``--summary-in GAITS
CONTACTS``, once per setting, reads gaits summaries written by ``--summary-out``. ``--figures``,
``--table`` and ``--parquet`` may be given apart, so that the figures job and the table and
summary rules each call only their part.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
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
from hexapod_ga.runfolder import atomic, layout  # noqa: E402

# What `hexapod_ga.replay.best_gait` writes in each run folder (names kept in hexapod_ga.runfolder)
GAIT, CONTACTS = layout.GAIT_PARQUET, layout.CONTACTS
# Table columns: (gait.parquet column, header, format, with s.d.); the s.d. of the duty factor
# and the stride frequency are in gaits.parquet only, so that three strategies fit the page.
MEASURES: tuple[tuple[str, str, str, bool], ...] = (
    ("tripod_index", r"$T$", "{:.2f}", True),
    ("mean_duty_factor", r"$\beta$", "{:.2f}", False),
    ("stride_frequency", r"$f_s$", "{:.2f}", False),
)
# How the runs fell (hexapod_ga.replay.best_gait, with the walking fitness's fall rule), where gait.parquet
# has them: (column, header, format); `fell` is a bool, shown as the seeds that fell of those
# replayed.
FALL_MEASURES: tuple[tuple[str, str, str], ...] = (
    ("airborne_fraction", r"air", "{:.2f}"),
    ("max_tilt_deg", r"tilt ($^\circ$)", "{:.0f}"),
    ("fell", r"fell", "{}"),
)
DISABLED_COLOUR = "#949494"
# gait.parquet written before replays named their engine is PyBullet's, the only engine then;
# a run from before the fitness group was scored by the paper's fitness, the only one then.
DEFAULT_ENGINE = "pybullet"
DEFAULT_FITNESS = "paper"
# The fitness's name in the gaits frames: `fitness` is the replayed fitness (m) in gait.parquet.
FITNESS_NAME = layout.FITNESS_NAME


# -- reading ------------------------------------------------------------------------------
def read_runs(run_dirs: Sequence[Path | str]) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    """Every run's gait row (one frame) and contacts (by run key ``footfall_...`` stem)."""
    rows: list[pd.DataFrame] = []
    contacts: dict[str, pd.DataFrame] = {}
    for run_dir in map(Path, run_dirs):
        for name in (GAIT, CONTACTS):
            if not (run_dir / name).is_file():
                raise FileNotFoundError(
                    f"{run_dir / name} is missing: run `python -m hexapod_ga.replay {run_dir}`"
                )
        row = _with_engine(pd.read_parquet(run_dir / GAIT))
        if FITNESS_NAME not in row:
            row.insert(1, FITNESS_NAME, _fitness_of_run(run_dir))
        row["run_dir"] = str(run_dir)
        stem = footfall_stem(row.iloc[0])
        if stem in contacts:
            same = next(str(r.loc[0, "run_dir"]) for r in rows if footfall_stem(r.iloc[0]) == stem)
            raise ValueError(f"{run_dir} and {same} are the same run ({stem})")
        rows.append(row)
        contacts[stem] = pd.read_parquet(run_dir / CONTACTS)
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
    manifest = run_dir / layout.MANIFEST
    if not manifest.is_file():
        return DEFAULT_FITNESS
    fitness = atomic.read_json(manifest).get("config", {}).get("fitness", {})
    return str(fitness.get("name", DEFAULT_FITNESS))


def _setting(row: pd.Series) -> dict[str, str]:
    """A gaits row's setting in the keys of :func:`labels.setting_label`."""
    return {"engine": str(row["engine"]), "fitness": str(row[FITNESS_NAME])}


def write_summary(
    frame: pd.DataFrame, contacts: dict[str, pd.DataFrame], gaits_path: Path, contacts_path: Path
) -> None:
    """The gaits summary of a scale: one row per run, and every run's contacts in one table."""
    atomic.atomic_write_parquet(Path(gaits_path), frame)
    long = pd.concat(
        [table.assign(run=stem) for stem, table in contacts.items()], ignore_index=True
    )
    atomic.atomic_write_parquet(Path(contacts_path), long)


def read_summary(
    gaits_path: Path | str, contacts_path: Path | str
) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    """What ``write_summary`` wrote, as ``read_runs`` returns it."""
    frame = _with_engine(pd.read_parquet(gaits_path))
    if FITNESS_NAME not in frame:  # a summary from before the fitness group: the paper's
        frame.insert(1, FITNESS_NAME, DEFAULT_FITNESS)
    frame["ablate"] = frame["ablate"].astype(str)
    long = pd.read_parquet(contacts_path)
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


# -- the table ----------------------------------------------------------------------------
SETTING_COLUMNS = ("engine", FITNESS_NAME)


def _settings(frame: pd.DataFrame) -> list[tuple[str, str]]:
    """The (engine, fitness) pairs of a frame, PyBullet first, then the paper's fitness first."""
    pairs = {tuple(map(str, pair)) for pair in frame[list(SETTING_COLUMNS)].to_numpy()}
    return sorted(pairs, key=labels.setting_rank)


def _of_setting(frame: pd.DataFrame, setting: tuple[str, str]) -> pd.DataFrame:
    engine, fitness = setting
    return frame[(frame["engine"] == engine) & (frame[FITNESS_NAME] == fitness)]


def _fall_columns(frame: pd.DataFrame) -> list[str]:
    """The fall measures the replays recorded (none for replays from before them)."""
    return [column for column, *_ in FALL_MEASURES if column in frame]


def summary(frame: pd.DataFrame) -> pd.DataFrame:
    """One row per engine, fitness, condition and strategy (canonical order):
    ``{measure}_mean/_sd/_n`` of the gait measures, and of the fall measures the replays have.

    Means and s.d. (ddof 1) over the seeds whose value is finite; ``_n`` counts them. For
    ``fell`` the mean is the fraction of those seeds whose best gait fell.
    """
    measures = [column for column, *_ in MEASURES] + _fall_columns(frame)
    rows = []
    for setting in _settings(frame):
        of_setting = _of_setting(frame, setting)
        for ablate in labels.ordered(of_setting["ablate"], labels.CONDITIONS):
            for strategy in labels.ordered(of_setting["strategy"], labels.STRATEGIES):
                chosen = (of_setting["ablate"] == ablate) & (of_setting["strategy"] == strategy)
                runs = of_setting[chosen]
                if runs.empty:
                    continue
                row: dict[str, object] = {
                    **dict(zip(SETTING_COLUMNS, setting, strict=True)),
                    "ablate": ablate,
                    "strategy": strategy,
                    "seeds": int(runs["seed"].nunique()),
                }
                for column in measures:
                    # a bool column with gaps (older replays) reads as object: None -> NaN
                    values = pd.to_numeric(runs[column], errors="coerce").to_numpy(dtype=float)
                    values = values[np.isfinite(values)]
                    row[f"{column}_mean"] = values.mean() if values.size else np.nan
                    row[f"{column}_sd"] = values.std(ddof=1) if values.size > 1 else np.nan
                    row[f"{column}_n"] = int(values.size)
                rows.append(row)
    return pd.DataFrame(rows)


def _cell(mean: float, sd: float, fmt: str) -> str:
    if not np.isfinite(mean):
        return "--"
    if not np.isfinite(sd):
        return f"${fmt.format(mean)}$"
    return f"${fmt.format(mean)} \\pm {fmt.format(sd)}$"


def _fell_cell(mean: float, n: int) -> str:
    """``1/2``: of the ``n`` seeds replayed, how many best gaits fell."""
    if not n or not np.isfinite(mean):
        return "--"
    return f"{round(mean * n)}/{n}"


def _tabular(
    table: pd.DataFrame,
    strategies: list[str],
    measures: list[tuple],
    cell: Callable[..., str],
    axes: list[str],
) -> dict[str, list[str]]:
    """One booktabs tabular of ``measures`` per strategy, a block of rows per setting (named by
    the setting ``axes`` that differ); ``cell(row, *measure)`` writes a cell."""
    k = len(measures)
    head2 = ["condition"] + [header for _, header, *_ in measures] * len(strategies)
    body = []
    settings = _settings(table)
    for i, setting in enumerate(settings):
        of_setting = _of_setting(table, setting)
        if len(settings) > 1:
            body += [r"\midrule"] if i else []
            name = labels.setting_label(dict(zip(labels.SETTING_AXES, setting, strict=True)), axes)
            body.append(rf"\multicolumn{{{len(head2)}}}{{l}}{{\textbf{{{name}}}}} \\")
        for ablate in labels.ordered(of_setting["ablate"], labels.CONDITIONS):
            cells = [labels.condition_label(ablate)]
            for strategy in strategies:
                chosen = (of_setting["ablate"] == ablate) & (of_setting["strategy"] == strategy)
                match = of_setting[chosen]
                for measure in measures:
                    cells.append("--" if match.empty else cell(match.iloc[0], *measure))
            body.append(" & ".join(cells) + r" \\")
    return {
        "columns": "l" + "r" * (k * len(strategies)),
        "head1": [""] + [rf"\multicolumn{{{k}}}{{c}}{{{s}}}" for s in strategies],
        "rules": [
            rf"\cmidrule(lr){{{2 + k * i}-{1 + k * (i + 1)}}}" for i in range(len(strategies))
        ],
        "head2": head2,
        "body": body,
    }


def _gait_cell(r: pd.Series, column: str, _header: str, fmt: str, with_sd: bool) -> str:
    return _cell(r[f"{column}_mean"], r[f"{column}_sd"] if with_sd else np.nan, fmt)


def _fall_cell_of(r: pd.Series, column: str, _header: str, fmt: str) -> str:
    if f"{column}_mean" not in r:
        return "--"
    if column == "fell":
        return _fell_cell(r["fell_mean"], int(r["fell_n"]))
    return _cell(r[f"{column}_mean"], np.nan, fmt)


def to_latex(table: pd.DataFrame, frame: pd.DataFrame) -> str:
    """``gaits.tex``: a booktabs ``table`` (see the module's table); below the gait measures, a
    second tabular of the fall measures where the replays have them."""
    strategies = labels.ordered(table["strategy"], labels.STRATEGIES)
    settings = [dict(zip(labels.SETTING_AXES, s, strict=True)) for s in _settings(table)]
    axes = labels.varying_axes(settings)
    gait = _tabular(table, strategies, list(MEASURES), _gait_cell, axes)
    falls = _fall_columns(frame)
    extra = []
    if falls:
        shown = [m for m in FALL_MEASURES if m[0] in falls]
        extra.append(
            output.booktabs_tabular(**_tabular(table, strategies, shown, _fall_cell_of, axes))
        )
    return output.booktabs_table(
        caption=_caption(frame, falls),
        label="tab:gaits",
        tabcolsep="2.5pt",
        **gait,
        more=extra,
    )


def _caption(frame: pd.DataFrame, falls: Sequence[str] = ()) -> str:
    settings = [dict(zip(labels.SETTING_AXES, s, strict=True)) for s in _settings(frame)]
    engines = labels.ordered(frame["engine"], labels.ENGINES)
    fitnesses = labels.ordered(frame[FITNESS_NAME], labels.FITNESSES)
    blocks = " (one block of rows each)" if len(settings) > 1 else ""
    scales = ", ".join(sorted(frame["scale"].astype(str).unique()))
    seeds = labels.seeds_text(sorted(int(s) for s in frame["seed"].unique()))
    # A gait whose evaluation stopped at a fall (the walking fitness) is measured up to there.
    full = frame.groupby(frame["scale"].astype(str))["duration"].transform("max")
    windows = ", ".join(f"{w:g} s" for w in sorted(full.unique()))
    if (frame["duration"] < full).any():
        windows += " (a gait that fell is measured up to its fall)"
    text = (
        "Gaits of the best gait of each run, replayed: mean $\\pm$ s.d. over seeds of the tripod "
        "index $T$ (1: the tripods \\{RP, RA, LM\\} and \\{RM, LP, LA\\} alternate exactly; 0: "
        "no tripod, e.g.\\ all legs in phase or no rhythm; -- where the window holds fewer than "
        f"{gait_measures.MIN_CYCLES:g} CPG cycles), the mean duty factor $\\beta$ (fraction of the "
        "window a working foot is on the ground) and the stride frequency $f_s$ (Hz, from "
        "touchdown intervals; -- if no leg stepped twice), both means over seeds. A disabled "
        "leg is left out. "
    )
    if falls:
        described = {
            "airborne_fraction": "the fraction of the window's steps with all feet in the air "
            "(air)",
            "max_tilt_deg": "the largest tilt of the body from the vertical (tilt, degrees)",
            "fell": "how many of the seeds' best gaits fell (fell)",
        }
        text += (
            "Below, likewise: "
            + "; ".join(described[c] for c in falls)
            + "; means over seeds (-- where a replay did not record it). "
        )
    return text + (
        f"Engine {' and '.join(engines)}, fitness {' and '.join(fitnesses)}{blocks}, "
        f"scale {scales}, {seeds.replace('-', '--')}, window {windows}. "
        "Definitions: docs/gaits.md."
    )


def write_table(
    frame: pd.DataFrame, tex: Path | str | None = None, parquet: Path | str | None = None
) -> pd.DataFrame:
    """Write ``gaits.tex`` and/or ``gaits.parquet`` (atomic); return the table's frame."""
    table = summary(frame)
    if tex is not None:
        Path(tex).parent.mkdir(parents=True, exist_ok=True)
        atomic.atomic_write_bytes(Path(tex), to_latex(table, frame).encode())
    if parquet is not None:
        Path(parquet).parent.mkdir(parents=True, exist_ok=True)
        atomic.atomic_write_parquet(Path(parquet), table)
    return table


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m hexapod_ga.report.gait_summary", description=__doc__.split("\n\n")[0]
    )
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--runs", nargs="+", type=Path, help="run folders (replayed)")
    source.add_argument("--runs-file", type=Path, help="a file listing run folders, one a line")
    source.add_argument(
        "--summary-in",
        nargs=2,
        action="append",
        type=Path,
        metavar=("GAITS", "CONTACTS"),
        help="read a gaits summary written by --summary-out instead of run folders (once per "
        "engine)",
    )
    parser.add_argument(
        "--summary-out",
        nargs=2,
        type=Path,
        metavar=("GAITS", "CONTACTS"),
        help="write the gaits summary: one row per run, and all runs' contacts",
    )
    parser.add_argument("--figures", type=Path, help="folder for the footfall diagrams")
    parser.add_argument("--table", type=Path, help="gaits.tex to write")
    parser.add_argument("--parquet", type=Path, help="gaits.parquet (the table's numbers) to write")
    args = parser.parse_args(argv)
    if not any((args.figures, args.table, args.parquet, args.summary_out)):
        parser.error("nothing to do: give --summary-out, --figures, --table or --parquet")
    try:
        if args.summary_in is not None:
            frame, contacts = read_summaries(args.summary_in)
        else:
            if args.runs_file is not None:
                lines = args.runs_file.read_text().splitlines()
                run_dirs = [Path(line.strip()) for line in lines if line.strip()]
            else:
                run_dirs = args.runs
            frame, contacts = read_runs(run_dirs)
    except ValueError as error:
        parser.error(str(error))
    if args.summary_out is not None:
        write_summary(frame, contacts, *args.summary_out)
        print(f"wrote {args.summary_out[0]} and {args.summary_out[1]} ({len(frame)} runs)")
    if args.figures is not None:
        figures = write_footfall_figures(frame, contacts, args.figures)
        print(f"wrote {len(figures)} footfall files in {args.figures}")
    if args.table is not None or args.parquet is not None:
        write_table(frame, args.table, args.parquet)
        written = " and ".join(str(p) for p in (args.table, args.parquet) if p is not None)
        print(f"wrote {written}")


if __name__ == "__main__":
    main()
