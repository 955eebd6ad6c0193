"""The results table, ``reports/results.tex``, from the summaries only (one per setting: engine
and fitness).

One row per condition (all legs working, leg 0..5 disabled); with two settings (two engines, two
fitnesses, or both), one block of such rows per setting (PyBullet first, then the paper's
fitness first), each headed by what differs between the settings (the engine's name, the
fitness, or both) and its common evaluation count, so that the paper's comparison reads down the
same columns under each. For
each strategy: the best fitness at the common evaluation count, mean +- s.d. over seeds (the
best mean of the row in bold), and its convergence speed ``g90``: the effective generations
until the mean best-so-far curve over seeds reaches 90 % of its value at the common evaluation
count. For decentralized against coev: the two-sided Mann-Whitney U p-value, Holm-corrected
across the conditions, and the Vargha-Delaney A12 (the probability that a decentralized run
beats a coev run). Each setting's numbers come from its own runs only: its own common count,
its own Holm family.

The numbers are computed by :func:`results` (a data frame per setting, tested against
``finals.parquet``) and typeset by :func:`to_latex` (booktabs; nothing else needed in the
preamble).

Command line (what the Snakemake rule ``table`` calls); ``--curves``, ``--finals`` and
``--meta`` take one file per setting, in the same order::

    python -m hexapod_ga.report.tables.table \\
        --curves data/summary/pybullet/paper/demo/curves.parquet \\
        --finals data/summary/pybullet/paper/demo/finals.parquet \\
        --meta data/summary/pybullet/paper/demo/meta.json --out reports/results.tex
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from hexapod_ga.report import command_line, labels, output
from hexapod_ga.report.statistics import stats
from hexapod_ga.report.statistics.plan import COMPARED
from hexapod_ga.runfolder import atomic

CONVERGENCE_FRACTION = 0.9


def add_comparison_columns(
    head1: list[str], head2: list[str], rules: list[str], first: int
) -> None:
    """Append the two columns of the COMPARED test (p_Holm, A12) from column ``first`` on."""
    # two lines, so that the header is no wider than its two narrow columns
    pair = rf"\begin{{tabular}}{{@{{}}c@{{}}}}{COMPARED[0]}\\vs {COMPARED[1]}\end{{tabular}}"
    head1.append(rf"\multicolumn{{2}}{{c}}{{{pair}}}")
    head2 += [r"$p_\mathrm{Holm}$", r"$A_{12}$"]
    rules.append(rf"\cmidrule(lr){{{first}-{first + 1}}}")


def results(curves: pd.DataFrame, finals: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """The table's numbers of one setting's summary, one row per condition of
    ``meta["conditions"]``.

    Columns: ``engine``, ``fitness`` and ``ablate``; for each strategy ``s`` of
    ``meta["strategies"]``: ``{s}_mean``, ``{s}_sd`` (``ddof=1``), ``{s}_n`` of
    ``best_fitness_common``; ``{s}_g90`` (effective generations). Then ``p`` (two-sided
    Mann-Whitney U, decentralized vs coev), ``p_holm`` (Holm over the conditions) and ``a12``;
    NaN where a strategy or a test is missing.
    """
    conditions, strategies = meta["conditions"], meta["strategies"]
    common = meta["common_evaluations"]
    per_generation = meta["effective_generation"]
    rows, pairs = [], []
    for ablate in conditions:
        row: dict[str, float | str] = {
            "engine": meta["engine"],
            "fitness": meta["fitness"],
            "ablate": ablate,
        }
        for strategy in strategies:
            values = _sample(finals, strategy, ablate)
            row[f"{strategy}_mean"] = values.mean() if values.size else np.nan
            row[f"{strategy}_sd"] = values.std(ddof=1) if values.size > 1 else np.nan
            row[f"{strategy}_n"] = values.size
            one = curves[
                (curves["strategy"] == strategy)
                & (curves["ablate"] == ablate)
                & (curves["evaluations"] <= common)
            ]
            mean_best = one.groupby("evaluations")["best_so_far"].mean()
            row[f"{strategy}_g90"] = stats.generations_to_fraction(
                mean_best.index.to_numpy() / per_generation,
                mean_best.to_numpy(),
                CONVERGENCE_FRACTION,
            )
        a, b = (_sample(finals, s, ablate) for s in COMPARED)
        row["a12"] = stats.vargha_delaney_a12(a, b)
        rows.append(row)
        pairs.append((a, b))
    return pd.DataFrame(rows).assign(**stats.location_tests(pairs).columns())


def to_latex(parts: Sequence[tuple[pd.DataFrame, dict]]) -> str:
    """The table as a booktabs ``table`` environment (see the module's docstring).

    Args:
        parts: for each setting, in the order shown, its :func:`results` and its ``meta.json``.
    """
    if not parts:
        raise ValueError("no summaries to tabulate")
    metas = [meta for _, meta in parts]
    strategies = labels.ordered(
        [s for meta in metas for s in meta["strategies"]], labels.STRATEGIES
    )
    compare = all(s in strategies for s in COMPARED)
    columns = "l" + "rr" * len(strategies) + ("rr" if compare else "")
    head1 = [""] + [rf"\multicolumn{{2}}{{c}}{{{s}}}" for s in strategies]
    head2 = ["condition"] + [r"fitness (m)", r"$g_{90}$"] * len(strategies)
    rules = [rf"\cmidrule(lr){{{2 + 2 * i}-{3 + 2 * i}}}" for i in range(len(strategies))]
    if compare:
        add_comparison_columns(head1, head2, rules, first=2 + 2 * len(strategies))

    axes = labels.varying_axes(metas)
    # each row names its condition by its setting's robot and damage
    parts = [
        (table.assign(legs=labels.legs_of(meta), damage=labels.damage_of(meta)), meta)
        for table, meta in parts
    ]
    body = output.block_rows(
        parts,
        heading=lambda meta: _setting_heading(meta, axes),
        cells=lambda row: _row_cells(row, strategies, compare),
        width=len(head2),
    )

    return output.booktabs_table(
        caption=_caption(metas, max(len(table) for table, _ in parts))
        + labels.untested_note(table for table, _ in parts),
        label="tab:results",
        tabcolsep="3pt",
        columns=columns,
        head1=head1,
        rules=rules,
        head2=head2,
        body=body,
    )


def _row_cells(row: pd.Series, strategies: Sequence[str], compare: bool) -> list[str]:
    """One condition's cells: its label, then per strategy fitness and g90, then the test."""
    means = {s: output.fixed(row.get(f"{s}_mean", np.nan)) for s in strategies}
    best = output.largest(means.values())
    cells = [labels.condition_label(row["ablate"], row["legs"], row["damage"])]
    for s in strategies:
        sd = row.get(f"{s}_sd", np.nan)
        cells.append(_mean_sd(means[s], sd, bold=means[s] is not None and means[s] == best))
        cells.append(_generations(row.get(f"{s}_g90", np.nan)))
    if compare:
        cells += output.comparison_cells(row["p_holm"], row["a12"])
    return cells


def _setting_heading(meta: dict, axes: Sequence[str]) -> str:
    """``\\textbf{MuJoCo}: after 1,500 evaluations (30 effective generations)``, naming the
    setting by the ``axes`` that differ between the blocks (engine, fitness or both)."""
    return (
        rf"\textbf{{{labels.setting_label(meta, axes)}}}: after "
        f"{meta['common_evaluations']:,} evaluations ({meta['common_generations']} effective "
        "generations)"
    )


def _caption(metas: Sequence[dict], n_conditions: int) -> str:
    if len(metas) == 1:
        (meta,) = metas
        common = meta["common_evaluations"]
        text = (
            f"Best fitness (m) after {common:,} evaluations ({meta['common_generations']} "
            "effective generations of 50), the largest count all runs reached: mean $\\pm$ s.d. "
            "over seeds, the best of each row in bold. $g_{90}$: effective generations until the "
            "mean best-so-far curve over seeds of that strategy and condition reaches "
            "90\\,\\% of its value at that count."
        )
        family = _conditions(n_conditions)
    else:
        axes = labels.varying_axes(metas)
        names = _and([labels.setting_label(meta, axes) for meta in metas])
        # what a block of rows is of: engine, fitness, leg count, damage, or two of them
        block = " and ".join(labels.AXIS_NOUNS[axis] for axis in axes)
        text = (
            f"The same sweep under {names}, one block of rows each. Best fitness (m) after the "
            f"largest evaluation count all runs of the {block} reached (in its heading): mean "
            "$\\pm$ s.d. over seeds, the best of each row in bold. $g_{90}$: effective "
            f"generations until the mean best-so-far curve over seeds of that {block}, strategy "
            "and condition reaches 90\\,\\% of its value at that count."
        )
        family = f"{_conditions(n_conditions)} of each {block}"
    strategies = {s for meta in metas for s in meta["strategies"]}
    if all(s in strategies for s in COMPARED):
        text += (
            f" $p_\\mathrm{{Holm}}$: two-sided Mann--Whitney U test of {COMPARED[0]} against "
            f"{COMPARED[1]}, Holm-corrected across {family}; $A_{{12}}$: "
            f"Vargha--Delaney effect size, the probability that a {COMPARED[0]} run beats a "
            f"{COMPARED[1]} run."
        )
    return f"{text} {labels.provenance_sentence(metas)}"


def _conditions(n: int) -> str:
    """``"the 4 conditions"``, or ``"the one condition"``."""
    return "the one condition" if n == 1 else f"the {n} conditions"


def _and(names: Sequence[str]) -> str:
    """``"A and B"``, ``"A, B and C"``."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def _sample(finals: pd.DataFrame, strategy: str, ablate: str) -> np.ndarray:
    chosen = (finals["strategy"] == strategy) & (finals["ablate"] == ablate)
    return finals.loc[chosen, "best_fitness_common"].to_numpy(dtype=float)


def _mean_sd(mean: str | None, sd: float, bold: bool) -> str:
    if mean is None:
        return "--"
    sd_text = output.fixed(sd)
    if bold:
        mean = rf"\mathbf{{{mean}}}"
        sd_text = sd_text and rf"\mathbf{{{sd_text}}}"
    return f"${mean} \\pm {sd_text}$" if sd_text else f"${mean}$"


def _generations(value: float) -> str:
    if not np.isfinite(value):
        return "--"
    return f"{value:g}"


def main(argv: Sequence[str] | None = None) -> None:
    summaries, args = command_line.summaries_from_command_line(
        "python -m hexapod_ga.report.tables.table",
        __doc__.split("\n\n")[0],
        "results.tex to write",
        argv,
    )
    out = args.out
    parts = [(results(curves, finals, meta), meta) for curves, finals, meta in summaries]
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic.atomic_write_bytes(out, to_latex(parts).encode())
    settings = "; ".join(labels.setting_label(meta) for _, meta in parts)
    print(f"wrote {out} ({settings})")


if __name__ == "__main__":
    main()
