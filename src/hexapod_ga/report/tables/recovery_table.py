"""The recovery table, ``reports/recovery.tex``: how each strategy recovers when a leg fails
mid-run (``docs/damage.md``), from the summaries only.

One block per damaged setting (:mod:`summaries.damaged_settings`), a row per strategy (and
condition, where the setting has more than one), each cell over the strategy's seeds, in three
tabulars under one caption:

- **at the damage**: the best fitness found before it and that gait scored again with the leg
  failed (mean +- s.d.), and the fraction kept (the mean of each run's);
- **after it**: each strategy's generations in 300, 600 and 900 evaluations after the damage, the
  best so far then (mean +- s.d.), and the share of the loss regained after 900;
- **against what**: the evaluations until the best so far regains 90 % of the fitness before
  the damage (median over the runs, counting a run that never does at the evaluations it had
  left) and how many never do; the undamaged twin's best at the same count of evaluations in all
  (the budget); the baselines, the same strategy evolved with the damaged leg disabled from the
  start, at the evaluations the damaged runs had after the damage and at the budget, untested
  (marked with a dagger: no verdict rests on them).

The test of the claim is in the findings (:mod:`statistics.recovery_tests`).

Command line (what the Snakemake rule for the recovery table calls): every setting of the
sweep, ``--curves``, ``--finals`` and ``--meta`` one file per setting in the same order, and
optionally a summary folder of baselines where the twins have none::

    python -m hexapod_ga.report.tables.recovery_table \\
        --curves data/summary/pybullet/walking/window/curves.parquet \\
        data/summary/pybullet/walking/window/damage-1-locked-at-600/curves.parquet \\
        --finals ... --meta ... \\
        [--baseline docs/results/window/data/summary/pybullet/walking/window] \\
        --out reports/recovery.tex
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hexapod_ga.config.usage import UsageError, refuse
from hexapod_ga.report import command_line, labels, output
from hexapod_ga.report.summaries import damaged_settings, recovery
from hexapod_ga.report.summaries.damaged_settings import DamagedSetting
from hexapod_ga.runfolder import atomic

PROG = "python -m hexapod_ga.report.tables.recovery_table"
_PERCENT = round(100 * recovery.LEVEL)
_LAST = recovery.AFTER[-1]
# the baselines at the evaluations after the damage (900) and at the budget (1,500)
BASELINE_COLUMNS = ("baseline_after", "baseline_budget")


def results(setting: DamagedSetting) -> pd.DataFrame:
    """The table's numbers of one damaged setting: one row per condition and strategy.

    Columns: ``ablate``, ``strategy``, ``n`` (runs); ``{m}_mean`` and ``{m}_sd`` (``ddof=1``)
    of ``before``, ``after`` (at the damage), ``best_after_{k}`` and ``regained_after_900``;
    ``kept_at_damage`` (the mean of the runs'); ``generations_after_{k}``;
    ``evaluations_to_90`` (median) and ``censored_90`` (how many runs never regained 90 %);
    ``twin_{mean,sd,n}`` (the undamaged runs' best at the budget) and
    ``baseline_after_{mean,sd}``, ``baseline_budget_{mean,sd}``, ``baseline_n`` (the leg
    disabled from the start, at the evaluations after the damage and at the budget; NaN and 0
    where there are none) and ``baseline_from`` (``"twin"``, ``"baseline"`` or ``""``).
    """
    curves, finals, meta = setting.damaged
    runs = recovery.recovery_runs(curves, finals, meta)
    budget = int(meta["budget"])
    rows = []
    for ablate in meta["conditions"]:
        for strategy in meta["strategies"]:
            one = runs[(runs["strategy"] == strategy) & (runs["ablate"] == ablate)]
            if one.empty:
                continue
            row: dict[str, Any] = {"ablate": ablate, "strategy": strategy, "n": len(one)}
            for column in ("before", "after", *(f"best_after_{k}" for k in recovery.AFTER)):
                row |= _mean_sd(column, one[column].to_numpy(dtype=float))
            row |= _mean_sd(f"regained_after_{_LAST}", one[f"regained_after_{_LAST}"].to_numpy())
            row["kept_at_damage"] = float(one["kept_at_damage"].mean())
            for k in recovery.AFTER:
                row[f"generations_after_{k}"] = int(one[f"generations_after_{k}"].iloc[0])
            row[f"evaluations_to_{_PERCENT}"] = float(one[f"evaluations_to_{_PERCENT}"].median())
            row[f"censored_{_PERCENT}"] = int(one[f"censored_{_PERCENT}"].sum())
            twin = damaged_settings.best_at_each(setting.twin[0], strategy, ablate, budget)
            row |= _mean_sd("twin", twin) | {"twin_n": twin.size}
            row |= _baselines(setting, strategy, baseline_counts(meta, one))
            rows.append(row)
    return pd.DataFrame(rows)


def baseline_counts(meta: dict, runs: pd.DataFrame) -> tuple[int, int]:
    """The counts the baselines are read at: the evaluations the damaged runs had after the
    damage (900 of 1,500 after 600), and the budget."""
    budget = int(meta["budget"])
    return budget - int(runs["damage_at"].iloc[0]), budget


def _baselines(setting: DamagedSetting, strategy: str, counts: tuple[int, int]) -> dict:
    """The baselines' columns of a strategy's row (:func:`results`)."""
    found = damaged_settings.baseline_runs(setting, strategy)
    row: dict[str, Any] = {"baseline_from": ""}
    if found is not None:
        row["baseline_from"] = "twin" if found[0] is setting.twin else "baseline"
    for name, count in zip(BASELINE_COLUMNS, counts, strict=True):
        values = np.array([])
        if found is not None:
            values = damaged_settings.best_at_each(found[0][0], strategy, found[1], count)
        row |= _mean_sd(name, values) | {"baseline_n": values.size}
    return row


def _mean_sd(name: str, values: np.ndarray) -> dict[str, float]:
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return {
        f"{name}_mean": float(values.mean()) if values.size else np.nan,
        f"{name}_sd": float(values.std(ddof=1)) if values.size > 1 else np.nan,
    }


# -- the table ------------------------------------------------------------------------------
def to_latex(parts: Sequence[tuple[pd.DataFrame, DamagedSetting]]) -> str:
    """``recovery.tex``: three booktabs tabulars under one caption, a block of rows per damaged
    setting where there is more than one.

    Args:
        parts: for each damaged setting, its :func:`results` and the setting.
    """
    if not parts:
        raise ValueError("no damaged setting to tabulate")
    blocks = [(table, setting.damaged[2]) for table, setting in parts]
    several = _several(blocks)
    made = []
    for head1, rules, head2, cells in _tabulars(blocks[0][1]):
        body = output.block_rows(
            blocks,
            heading=lambda meta: rf"\textbf{{{damaged_settings.heading(meta)}}}",
            cells=lambda row, cells=cells: cells(row, several),
            width=len(head2),
        )
        columns = "l" + "r" * (len(head2) - 1)
        made.append(dict(columns=columns, head1=head1, rules=rules, head2=head2, body=body))
    first, *more = made
    return output.booktabs_table(
        caption=_caption(parts),
        label="tab:recovery",
        tabcolsep="4pt",
        **first,
        more=[output.booktabs_tabular(**tabular) for tabular in more],
    )


def _tabulars(meta: dict) -> list[tuple[list[str], list[str], list[str], Callable]]:
    """Each tabular's two header rows, its rules and its cells' function: at the damage, after
    it, against what."""
    budget, after = int(meta["budget"]), int(meta["budget"]) - int(meta["damage"]["at"])
    disabled = _two_lines("disabled from", r"the start$^\dagger$")
    return [
        (
            ["", r"\multicolumn{3}{c}{at the damage}"],
            [r"\cmidrule(lr){2-4}"],
            ["strategy", "before (m)", "after (m)", "kept"],
            _damage_cells,
        ),
        (
            ["", r"\multicolumn{4}{c}{evaluations after the damage}", ""],
            [r"\cmidrule(lr){2-5}"],
            ["strategy", "generations", *(f"{k:,} (m)" for k in recovery.AFTER), "regained"],
            _after_cells,
        ),
        (
            [
                "",
                rf"\multicolumn{{2}}{{c}}{{to {_PERCENT}\,\%}}",
                "undamaged",
                rf"\multicolumn{{2}}{{c}}{{{disabled}}}",
            ],
            [r"\cmidrule(lr){2-3}", r"\cmidrule(lr){5-6}"],
            ["strategy", "median", "never", f"{budget:,} (m)", f"{after:,} (m)", f"{budget:,} (m)"],
            _against_cells,
        ),
    ]


def _several(blocks) -> bool:
    """Whether any damaged setting has more than one condition (each row then names its own)."""
    return any(len(meta["conditions"]) > 1 for _, meta in blocks)


def _two_lines(first: str, second: str) -> str:
    return rf"\begin{{tabular}}{{@{{}}c@{{}}}}{first}\\{second}\end{{tabular}}"


def _name(row: pd.Series, several: bool) -> str:
    if not several:
        return row["strategy"]
    return f"{row['strategy']}, {labels.condition_label(row['ablate'])}"


def _damage_cells(row: pd.Series, several: bool) -> list[str]:
    kept = row["kept_at_damage"]
    percent = f"{100 * kept:.0f}\\,\\%" if np.isfinite(kept) else "--"
    return [_name(row, several), _cell(row, "before"), _cell(row, "after"), percent]


def _after_cells(row: pd.Series, several: bool) -> list[str]:
    generations = ", ".join(
        str(row[f"generations_after_{k}"]) if row[f"generations_after_{k}"] >= 0 else "--"
        for k in recovery.AFTER
    )
    cells = [_name(row, several), generations]
    cells += [_cell(row, f"best_after_{k}") for k in recovery.AFTER]
    return cells + [_cell(row, f"regained_after_{_LAST}")]


def _against_cells(row: pd.Series, several: bool) -> list[str]:
    median = row[f"evaluations_to_{_PERCENT}"]
    never = f"{row[f'censored_{_PERCENT}']} of {row['n']}"
    cells = [_name(row, several), f"{median:,.0f}" if np.isfinite(median) else "--", never]
    return cells + [_cell(row, "twin"), *(_cell(row, name) for name in BASELINE_COLUMNS)]


def _cell(row: pd.Series, name: str) -> str:
    mean, sd = output.fixed(row[f"{name}_mean"]), output.fixed(row[f"{name}_sd"])
    if mean is None:
        return "--"
    return f"${mean} \\pm {sd}$" if sd else f"${mean}$"


def _caption(parts: Sequence[tuple[pd.DataFrame, DamagedSetting]]) -> str:
    budget = int(parts[0][1].damaged[2]["budget"])
    text = (
        "Recovery when a leg fails mid-run, each strategy's runs: mean $\\pm$ s.d. over seeds. "
        "At the damage: the best fitness found before it, that gait scored again with the leg "
        "failed (where the best so far restarts) and the fraction it kept (the mean of the "
        "runs'). After it: the best so far "
        f"{', '.join(f'{k:,}' for k in recovery.AFTER)} evaluations after the damage, with the "
        "strategy's generations in those evaluations, and the share of the loss regained after "
        f"{_LAST:,}. To {_PERCENT}\\,\\%: the evaluations after the damage until the best so far "
        f"regains {_PERCENT}\\,\\% of the fitness before it, the median over the runs (a run "
        "that never does counted at the evaluations it had left) and how many never do. "
        f"Undamaged: the same strategy's runs of the same setting without damage, best after "
        f"{budget:,} evaluations in all. {_baseline_sentence(parts)} The test of the claim is "
        "in the findings."
    )
    for _, setting in parts:
        damaged = setting.damaged[2]
        provenance = labels.provenance(damaged).replace("-", "--")
        damage = damaged_settings.damage_label(damaged)
        if damage not in provenance:
            provenance = f"{damage}, {provenance}"
        text += f" {provenance[0].upper()}{provenance[1:]}."
    return text


def _baseline_sentence(parts: Sequence[tuple[pd.DataFrame, DamagedSetting]]) -> str:
    """Where the baselines come from: the twin, another summary (its provenance), or nowhere."""
    meta = parts[0][1].damaged[2]
    after = int(meta["budget"]) - int(meta["damage"]["at"])
    text = (
        "$^\\dagger$Untested, and carrying no verdict: the same strategy evolved with the "
        f"damaged leg disabled from the start, best after {after:,} evaluations (as many as "
        f"the damaged runs had after the damage) and after {int(meta['budget']):,}"
    )
    sources = {s for table, _ in parts for s in table["baseline_from"] if s}
    extra = [setting.baseline for _, setting in parts if setting.baseline is not None]
    if "baseline" in sources and extra:
        provenance = labels.provenance(extra[0][2]).replace("-", "--")
        whose = ""
        if "twin" in sources:  # some from the twin, some from the other summary: say whose
            taken = [t.loc[t["baseline_from"] == "baseline", "strategy"] for t, _ in parts]
            whose = f" for {', '.join(labels.ordered(pd.concat(taken), labels.STRATEGIES))}"
        text += f",{whose} from another summary ({provenance})"
    if not sources:
        text += "; none among the summaries given (--)"
    return text + "."


def write_table(summaries, baseline, out: Path) -> list[DamagedSetting]:
    """``out`` from every setting's summary and the optional baseline summary.

    Raises:
        UsageError: see :func:`damaged_settings.damaged_settings`.
    """
    settings = damaged_settings.damaged_settings(summaries, baseline)
    parts = [(results(setting), setting) for setting in settings]
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    atomic.atomic_write_bytes(Path(out), to_latex(parts).encode())
    return settings


def main(argv: Sequence[str] | None = None) -> None:
    summaries, args = command_line.summaries_from_command_line(
        PROG,
        __doc__.split("\n\n")[0],
        "recovery.tex to write",
        argv,
        options={
            "--baseline": {
                "type": Path,
                "metavar": "DIR",
                "help": "a summary folder of runs with the damaged leg disabled from the start, "
                "for settings whose twins have none",
            }
        },
    )
    try:
        baseline = None if args.baseline is None else damaged_settings.read_baseline(args.baseline)
        settings = write_table(summaries, baseline, args.out)
    except UsageError as error:
        refuse(PROG, error)
    names = "; ".join(damaged_settings.heading(setting.damaged[2]) for setting in settings)
    print(f"wrote {args.out} ({names})")


if __name__ == "__main__":
    main()
