"""What a sweep found about the paper's claims, ``reports/findings.md``, from the summaries only.

The paper claims that decentralized evolution is ahead of cooperative coevolution "even in
early stages of training", with "smoother convergence and reduced performance variance". For
each setting (engine, fitness) and condition this module puts both claims to the runs:

- **Ahead?** The best fitness found so far by each run after a fraction (:data:`CHECKPOINTS`)
  of the common evaluation count, mean +- s.d. over seeds per strategy; decentralized against
  coev: the Vargha-Delaney A12 (the probability that a decentralized run is ahead of a coev
  run) and the two-sided Mann-Whitney U p-value, Holm-corrected across the conditions of the
  setting at each checkpoint. At the whole count these are the numbers of ``results.tex``.
- **Variance.** The s.d. over seeds of each strategy's best fitness at the common count, the
  ratio decentralized / coev, and the Brown-Forsythe test of equal variances (Levene's test
  about the median, robust to the skewed fitness of failed runs), Holm-corrected across the
  conditions of the setting.

A verdict names the direction only when ``p_Holm < ALPHA``; otherwise it says no difference was
detected, which with a handful of seeds is not evidence of no difference.

:func:`ahead` and :func:`spread` compute the numbers (data frames, tested against the
summaries); :func:`to_markdown` typesets them; :func:`comparison_figure` draws A12 and the
spread over the whole budget (``reports/figures/{engine}/{fitness}/decentralized-vs-coev.*``).

Command line (what the Snakemake rule ``findings`` calls), one file per setting for each of
``--curves``, ``--finals`` and ``--meta``, in the same order::

    python -m hexapod_ga.report.findings --curves data/summary/pybullet/paper/demo/curves.parquet \\
        --finals data/summary/pybullet/paper/demo/finals.parquet \\
        --meta data/summary/pybullet/paper/demo/meta.json --out reports/findings.md
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy import stats as scipy_stats

from hexapod_ga import runfolder as records
from hexapod_ga.report import aggregate, labels, stats
from hexapod_ga.report.table import COMPARED

CHECKPOINTS = (0.25, 0.5, 1.0)  # fractions of the common evaluation count
ALPHA = 0.05
FIGURE_STEM = "decentralized-vs-coev"


def checkpoint_evaluations(meta: dict) -> list[int]:
    """The evaluation counts of :data:`CHECKPOINTS`: each fraction of the common count, rounded
    down to a whole effective generation (the curves have one row per effective generation)."""
    common, step = meta["common_evaluations"], meta["effective_generation"]
    counts = [max(step, int(fraction * common) // step * step) for fraction in CHECKPOINTS]
    return sorted(set(counts))


def best_so_far_at(curves: pd.DataFrame, evaluations: int) -> pd.DataFrame:
    """Each run's best fitness after ``evaluations`` (its curve's row at that count):
    ``strategy``, ``ablate``, ``seed``, ``best_so_far``."""
    at = curves[curves["evaluations"] == evaluations]
    runs = curves.drop_duplicates(["strategy", "ablate", "seed"])
    if len(at) != len(runs):
        raise ValueError(
            f"{len(runs) - len(at)} runs have no curve point at {evaluations} evaluations"
        )
    return at[["strategy", "ablate", "seed", "best_so_far"]].reset_index(drop=True)


def ahead(curves: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """The "ahead?" numbers of one setting: one row per condition and checkpoint.

    Columns: ``engine``, ``fitness``, ``ablate``, ``evaluations``; for each strategy ``s`` of
    ``meta["strategies"]``: ``{s}_mean``, ``{s}_sd`` (``ddof=1``), ``{s}_n``; then ``a12``,
    ``p`` and ``p_holm`` (Holm across the conditions at the same checkpoint) of decentralized
    against coev, and ``verdict``.
    """
    rows = []
    for evaluations in checkpoint_evaluations(meta):
        values = best_so_far_at(curves, evaluations)
        block = []
        for ablate in meta["conditions"]:
            row = _row_head(meta, ablate, evaluations)
            samples = {s: _sample(values, s, ablate, "best_so_far") for s in meta["strategies"]}
            for strategy, sample in samples.items():
                row |= _mean_sd(strategy, sample)
            a, b = (samples.get(s, np.array([])) for s in COMPARED)
            row["a12"] = stats.vargha_delaney_a12(a, b)
            row["p"] = stats.mann_whitney_u(a, b)[1]
            block.append(row)
        adjusted = stats.holm(np.array([row["p"] for row in block], dtype=float))
        for row, p_holm in zip(block, adjusted, strict=True):
            row["p_holm"] = p_holm
            row["verdict"] = _verdict(
                row["a12"] - 0.5, p_holm, (f"{COMPARED[0]} ahead", f"{COMPARED[1]} ahead")
            )
        rows += block
    order = {ablate: i for i, ablate in enumerate(meta["conditions"])}
    rows.sort(key=lambda row: (order[row["ablate"]], row["evaluations"]))  # stable: checkpoints
    return pd.DataFrame(rows)


def brown_forsythe(a: np.ndarray, b: np.ndarray) -> float:
    """The p-value of the Brown-Forsythe test of equal variances (Levene's about the median);
    NaN with fewer than two values in a sample, 1.0 when both samples are constant."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if a.size < 2 or b.size < 2:
        return float("nan")
    deviations = np.concatenate([np.abs(a - np.median(a)), np.abs(b - np.median(b))])
    if np.all(deviations == deviations[0]):
        return 1.0
    return float(scipy_stats.levene(a, b, center="median").pvalue)


def spread(finals: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """The variance numbers of one setting: one row per condition.

    Columns: ``engine``, ``fitness``, ``ablate``, ``evaluations`` (the common count); for each
    strategy ``s``: ``{s}_sd`` (``ddof=1``) and ``{s}_n`` of ``best_fitness_common``; then
    ``sd_ratio`` (decentralized / coev), ``p`` and ``p_holm`` (Brown-Forsythe, Holm across the
    conditions) and ``verdict``.
    """
    rows = []
    for ablate in meta["conditions"]:
        row = _row_head(meta, ablate, meta["common_evaluations"])
        samples = {s: _sample(finals, s, ablate, "best_fitness_common") for s in meta["strategies"]}
        for strategy, sample in samples.items():
            row[f"{strategy}_sd"] = sample.std(ddof=1) if sample.size > 1 else np.nan
            row[f"{strategy}_n"] = sample.size
        a, b = (samples.get(s, np.array([])) for s in COMPARED)
        sd_a, sd_b = (x.std(ddof=1) if x.size > 1 else np.nan for x in (a, b))
        row["sd_ratio"] = sd_a / sd_b if np.isfinite(sd_b) and sd_b > 0 else np.nan
        row["p"] = brown_forsythe(a, b)
        rows.append(row)
    table = pd.DataFrame(rows)
    table["p_holm"] = stats.holm(table["p"].to_numpy())
    table["verdict"] = [
        _verdict(
            np.log(ratio) if np.isfinite(ratio) and ratio > 0 else np.nan,
            p_holm,
            (f"{COMPARED[0]} varies more", f"{COMPARED[0]} varies less"),
        )
        for ratio, p_holm in zip(table["sd_ratio"], table["p_holm"], strict=True)
    ]
    return table


def to_markdown(parts: Sequence[tuple[pd.DataFrame, pd.DataFrame, dict]]) -> str:
    """``findings.md``: for each setting, in the order given (its :func:`ahead`, its
    :func:`spread` and its ``meta.json``), a heading and the two tables."""
    if not parts:
        raise ValueError("no summaries to report")
    lines = [
        "# Findings: decentralized against coev",
        "",
        f"A12: the probability that a {COMPARED[0]} run beats a {COMPARED[1]} run (0.5: no "
        "effect). p_Holm: two-sided Mann-Whitney U test (ahead?) or Brown-Forsythe test of equal "
        "variances (variance), Holm-corrected across the conditions of a setting (for ahead?, at "
        f"each evaluation count). A verdict names a direction only where p_Holm < {ALPHA:g}. "
        "Fitness in metres, mean ± s.d. over seeds.",
    ]
    for ahead_table, spread_table, meta in parts:
        strategies = meta["strategies"]
        lines += ["", f"## {labels.setting_label(meta)}", "", labels.provenance(meta) + ".", ""]
        lines += [
            "**Ahead?** Best fitness found after each number of evaluations:",
            "",
            _row(["condition", "evaluations", *strategies, "A12", "p_Holm", "verdict"]),
            _row(["---"] * (len(strategies) + 5)),
        ]
        for _, row in ahead_table.iterrows():
            cells = [labels.condition_label(row["ablate"]), f"{row['evaluations']:,}"]
            cells += [_mean_sd_text(row, s) for s in strategies]
            cells += [_number(row["a12"]), labels.p_value_text(row["p_holm"]), row["verdict"]]
            lines.append(_row(cells))
        common = meta["common_evaluations"]
        lines += [
            "",
            f"**Variance.** S.d. over seeds of the best fitness after {common:,} evaluations:",
            "",
            _row(
                [
                    "condition",
                    *(f"s.d. {s}" for s in strategies),
                    f"{COMPARED[0]} / {COMPARED[1]}",
                    "p_Holm",
                    "verdict",
                ]
            ),
            _row(["---"] * (len(strategies) + 4)),
        ]
        for _, row in spread_table.iterrows():
            cells = [labels.condition_label(row["ablate"])]
            cells += [_number(row.get(f"{s}_sd", np.nan)) for s in strategies]
            cells += [_number(row["sd_ratio"]), labels.p_value_text(row["p_holm"]), row["verdict"]]
            lines.append(_row(cells))
    return "\n".join(lines) + "\n"


def comparison_figure(curves: pd.DataFrame, meta: dict) -> plt.Figure:
    """Over the whole budget, per condition (columns): A12 of decentralized against coev on the
    best fitness so far (top, 0.5 dashed), and each strategy's s.d. over seeds (bottom). The
    caller adds the provenance footer (``figures``)."""
    conditions = meta["conditions"]
    fig, axes = plt.subplots(
        2,
        len(conditions),
        figsize=(3.2 * len(conditions) + 0.6, 4.8),
        sharex=True,
        squeeze=False,
        layout="constrained",
    )
    for column, ablate in enumerate(conditions):
        one = curves[curves["ablate"] == ablate]
        wide = one.pivot_table(
            index="evaluations", columns=["strategy", "seed"], values="best_so_far"
        )
        generations = wide.index.to_numpy() / meta["effective_generation"]
        top, bottom = axes[0, column], axes[1, column]
        if all(s in wide.columns.get_level_values(0) for s in COMPARED):
            a12 = [
                stats.vargha_delaney_a12(wide.loc[e, COMPARED[0]], wide.loc[e, COMPARED[1]])
                for e in wide.index
            ]
            top.plot(generations, a12, color="black", linewidth=1.2)
        top.axhline(0.5, color="grey", linestyle="--", linewidth=0.8)
        top.set_ylim(-0.02, 1.02)
        top.set_title(labels.condition_label(ablate))
        for strategy in meta["strategies"]:
            if strategy in wide.columns.get_level_values(0):
                sd = wide[strategy].std(axis=1, ddof=1)
                bottom.plot(
                    generations,
                    sd,
                    color=labels.STRATEGY_COLOURS.get(strategy, "grey"),
                    label=strategy,
                )
        bottom.set_xlabel(labels.GENERATIONS_AXIS)
        if column == 0:
            top.set_ylabel(f"A12, {COMPARED[0]}\nvs {COMPARED[1]}")
            bottom.set_ylabel("s.d. over seeds of\nbest fitness so far (m)")
    handles, names = axes[1, 0].get_legend_handles_labels()
    fig.legend(handles, names, loc="outside upper center", ncols=len(names))
    return fig


def _row_head(meta: dict, ablate: str, evaluations: int) -> dict[str, float | str | int]:
    """The columns every row of both tables starts with: which setting, condition and count."""
    return {
        "engine": meta["engine"],
        "fitness": meta["fitness"],
        "ablate": ablate,
        "evaluations": evaluations,
    }


def _sample(frame: pd.DataFrame, strategy: str, ablate: str, column: str) -> np.ndarray:
    chosen = (frame["strategy"] == strategy) & (frame["ablate"] == ablate)
    return frame.loc[chosen, column].to_numpy(dtype=float)


def _mean_sd(strategy: str, sample: np.ndarray) -> dict[str, float | int]:
    return {
        f"{strategy}_mean": sample.mean() if sample.size else np.nan,
        f"{strategy}_sd": sample.std(ddof=1) if sample.size > 1 else np.nan,
        f"{strategy}_n": sample.size,
    }


def _verdict(direction: float, p_holm: float, words: tuple[str, str]) -> str:
    """``words[0]`` for a positive direction, ``words[1]`` for a negative one, when
    ``p_holm < ALPHA``; otherwise that no difference was detected."""
    if not np.isfinite(p_holm) or not np.isfinite(direction):
        return "not tested"
    if p_holm >= ALPHA or direction == 0:
        return "no difference detected"
    return words[0] if direction > 0 else words[1]


def _row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def _number(value: float) -> str:
    return f"{value:.2f}" if np.isfinite(value) else "--"


def _mean_sd_text(row: pd.Series, strategy: str) -> str:
    mean, sd = row.get(f"{strategy}_mean", np.nan), row.get(f"{strategy}_sd", np.nan)
    if not np.isfinite(mean):
        return "--"
    return f"{mean:.2f} ± {sd:.2f}" if np.isfinite(sd) else f"{mean:.2f}"


def main(argv: Sequence[str] | None = None) -> None:
    summaries, out = aggregate.summaries_from_command_line(
        "python -m hexapod_ga.report.findings",
        __doc__.split("\n\n")[0],
        "findings.md to write",
        argv,
    )
    parts = [
        (ahead(curves, meta), spread(finals, meta), meta) for curves, finals, meta in summaries
    ]
    out.parent.mkdir(parents=True, exist_ok=True)
    records.atomic_write_bytes(out, to_markdown(parts).encode())
    print(f"wrote {out} ({'; '.join(labels.setting_label(m) for _, _, m in parts)})")


if __name__ == "__main__":
    main()
