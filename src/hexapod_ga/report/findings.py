"""What a sweep found about the paper's claims, ``reports/findings.md``, from the summaries only.

The paper claims that decentralized evolution is ahead of cooperative coevolution "even in
early stages of training", with "smoother convergence and reduced performance variance". For
each setting (engine, fitness) and condition this module puts both claims to the runs:

- **Ahead?** Each run's best fitness after a fraction (``checkpoints.CHECKPOINTS``) of the common
  evaluation count (and of each anchor count below it, ``--anchors``), mean +- s.d. over seeds
  and each strategy's generations; decentralized against each other strategy: A12 and the exact
  two-sided Mann-Whitney U p-value, Holm-corrected over the analysis plan's family
  (``statistics.plan``: the final count's over the conditions, the early checkpoints' over
  checkpoints and conditions), for each other strategy.
- **Variance.** The s.d. over seeds of each strategy's best fitness at the common count, the
  ratio decentralized / other, and Brown-Forsythe, Holm-corrected over the conditions.

A comparison is tested only where its seeds can support the test (docs/statistics.md);
otherwise its verdict says why not and it has no p-value. A verdict uses the plan's words: a
direction only where ``p_Holm < ALPHA``, "cannot tell" otherwise.

:func:`ahead` and :func:`spread` compute the numbers (data frames, tested against the
summaries); :func:`to_markdown` typesets them; :func:`comparison_figure` draws A12 and the
spread over the whole budget (``reports/figures/{engine}/{fitness}/decentralized-vs-others.*``).

A damaged setting (its ``meta.json`` has a ``damage`` entry: a leg fails mid-run) is put to the
plan's one claim for it, recovery (:mod:`statistics.recovery_tests`), in a section after the
others; the claims above are of the undamaged settings only.

Command line (what the Snakemake rule ``findings`` calls), one file per setting for each of
``--curves``, ``--finals`` and ``--meta``, in the same order::

    python -m hexapod_ga.report.findings --curves data/summary/pybullet/paper/demo/curves.parquet \\
        --finals data/summary/pybullet/paper/demo/finals.parquet \\
        --meta data/summary/pybullet/paper/demo/meta.json --out reports/findings.md
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from hexapod_ga import runfolder
from hexapod_ga.config.usage import UsageError, refuse
from hexapod_ga.report import command_line, labels
from hexapod_ga.report.statistics import (
    checkpoints,
    generation_counts,
    leg_counts,
    plan,
    recovery_tests,
    stats,
)
from hexapod_ga.report.statistics.checkpoints import best_so_far_at, checkpoint_evaluations
from hexapod_ga.report.statistics.plan import DECENTRALIZED, opponents
from hexapod_ga.report.summaries.damaged_settings import NONE, damage_of

if TYPE_CHECKING:
    pass

ALPHA = plan.ALPHA
# a checkpoint shown but in no family of the plan: its A12 is descriptive
NOT_PLANNED = "not in the plan"


def ahead(
    curves: pd.DataFrame,
    meta: dict,
    anchors: Sequence[int] = (),
    study: plan.Study | None = None,
) -> pd.DataFrame:
    """The "ahead?" numbers of one setting: one row per condition, checkpoint and opponent.

    Columns: ``engine``, ``fitness``, ``ablate``, ``evaluations``, ``generations`` (each
    strategy's, :func:`generation_counts.generations_text`), ``opponent``; for each strategy
    ``s`` of ``meta["strategies"]``: ``{s}_mean``, ``{s}_sd`` (``ddof=1``), ``{s}_n``; then,
    decentralized against the opponent, ``a12``, ``p`` and ``p_holm`` (Holm over the plan's
    family: at the common count the conditions, :data:`plan.FINAL`; before it the early
    checkpoints of ``study`` times the conditions, :data:`plan.EARLY`; NaN where not tested),
    ``untested`` (why not, or "": :func:`stats.location_tests`; :data:`NOT_PLANNED`), ``verdict``.
    """
    common = meta["common_evaluations"]
    counts = checkpoint_evaluations(meta, anchors)
    families = [
        (plan.FINAL, [common]),
        (plan.EARLY, [c for c in counts if plan.in_early_family(study, c, common)]),
        (None, [c for c in counts if c < common and not plan.in_early_family(study, c, common)]),
    ]
    rows = []
    for opponent in opponents(meta):
        for claim, family_counts in families:
            block, pairs = [], []
            for evaluations in family_counts:
                values = best_so_far_at(curves, evaluations)
                for ablate in meta["conditions"]:
                    row, pair = _ahead_row(meta, values, ablate, evaluations, opponent)
                    block.append(row)
                    pairs.append(pair)
            tests = stats.location_tests(pairs) if claim is not None else None
            for i, row in enumerate(block):
                if tests is None:
                    row |= {"p": np.nan, "p_holm": np.nan, "untested": NOT_PLANNED}
                    row["verdict"] = NOT_PLANNED
                    continue
                row |= _test_columns(tests, i)
                row["verdict"] = _verdict(row["a12"] - 0.5, tests, i, claim.words, opponent)
            rows += block
    conditions = {ablate: i for i, ablate in enumerate(meta["conditions"])}
    against = {opponent: i for i, opponent in enumerate(opponents(meta))}
    rows.sort(key=lambda r: (conditions[r["ablate"]], r["evaluations"], against[r["opponent"]]))
    return pd.DataFrame(rows)


def _ahead_row(meta, values, ablate, evaluations, opponent) -> tuple[dict, tuple]:
    """One condition's row at one checkpoint against one opponent, and its pair of samples."""
    row = _row_head(meta, ablate, evaluations) | {
        "generations": generation_counts.generations_text(meta, ablate, evaluations),
        "opponent": opponent,
    }
    samples = {s: _sample(values, s, ablate, "best_so_far") for s in meta["strategies"]}
    for strategy, sample in samples.items():
        row |= _mean_sd(strategy, sample)
    a, b = samples[DECENTRALIZED], samples[opponent]
    row["a12"] = stats.vargha_delaney_a12(a, b)
    return row, (a, b)


def spread(finals: pd.DataFrame, meta: dict) -> pd.DataFrame:
    """The variance numbers of one setting: one row per condition and opponent.

    Columns: ``engine``, ``fitness``, ``ablate``, ``evaluations`` (the common count),
    ``opponent``; for each strategy ``s``: ``{s}_sd`` (``ddof=1``) and ``{s}_n`` of
    ``best_fitness_common``; then ``sd_ratio`` (decentralized / opponent), ``p`` and ``p_holm``
    (Brown-Forsythe, Holm across the conditions; NaN where not tested), ``untested`` (why not,
    or ""; see :func:`stats.spread_tests`) and ``verdict``.
    """
    rows = []
    for opponent in opponents(meta):
        block, pairs, directions = [], [], []
        for ablate in meta["conditions"]:
            row = _row_head(meta, ablate, meta["common_evaluations"]) | {"opponent": opponent}
            samples = {
                s: _sample(finals, s, ablate, "best_fitness_common") for s in meta["strategies"]
            }
            for strategy, sample in samples.items():
                row[f"{strategy}_sd"] = sample.std(ddof=1) if sample.size > 1 else np.nan
                row[f"{strategy}_n"] = sample.size
            a, b = samples[DECENTRALIZED], samples[opponent]
            sd_a, sd_b = (x.std(ddof=1) if x.size > 1 else np.nan for x in (a, b))
            row["sd_ratio"] = sd_a / sd_b if np.isfinite(sd_b) and sd_b > 0 else np.nan
            block.append(row)
            pairs.append((a, b))
            directions.append(np.sign(sd_b - sd_a))  # positive: decentralized varies less
        tests = stats.spread_tests(pairs)
        for i, row in enumerate(block):
            row |= _test_columns(tests, i)
            row["verdict"] = _verdict(directions[i], tests, i, plan.VARIANCE.words, opponent)
        rows += block
    conditions = {ablate: i for i, ablate in enumerate(meta["conditions"])}
    rows.sort(key=lambda r: conditions[r["ablate"]])  # stable: opponents in order
    return pd.DataFrame(rows)


def to_markdown(
    parts: Sequence[tuple[pd.DataFrame, pd.DataFrame, dict]], study: plan.Study | None = None
) -> str:
    """``findings.md``: for each setting, in the order given (its :func:`ahead`, its
    :func:`spread` and its ``meta.json``), a heading and the two tables; ``study`` is the
    planned study the settings are of (None: none planned), whose shared runs it names."""
    if not parts:
        raise ValueError("no summaries to report")
    lines = [
        f"# Findings: {DECENTRALIZED} against each other strategy",
        "",
        f"A12: the probability that a {DECENTRALIZED} run beats a run of the other strategy "
        "(0.5: no effect). p_Holm: two-sided exact Mann-Whitney U test (ahead?) or "
        "Brown-Forsythe test of equal variances (variance), Holm-corrected over the analysis "
        "plan's family (docs/statistics.md), for each other strategy: at the common evaluation "
        "count over the conditions of a setting; before it over the early checkpoints times the "
        f'conditions; a count outside every family is shown, not tested ("{NOT_PLANNED}"). A '
        f'verdict names a direction only where p_Holm < {ALPHA:g}, and is "cannot tell" '
        "otherwise, which is not evidence that the strategies are alike. "
        'A comparison is tested only where its data can support the test: "too few seeds" '
        "where no outcome of that many seeds could give p_Holm < "
        f"{ALPHA:g} (Mann-Whitney) or there are fewer than {stats.MIN_SPREAD_SEEDS} seeds per "
        'strategy (Brown-Forsythe), "cannot be tested" where the values are degenerate (all '
        "tied, or equal deviations from the median). Fitness in metres, mean ± s.d. over seeds; "
        "generations: each strategy's whole generations after that many evaluations.",
    ]
    for sentence in study.shared_runs_sentences() if study is not None else ():
        lines += ["", sentence]
    for ahead_table, spread_table, meta in parts:
        lines += ["", f"## {labels.setting_label(meta)}", "", labels.provenance(meta) + ".", ""]
        if not opponents(meta):
            lines.append(f"Nothing to compare: {DECENTRALIZED} and another strategy are needed.")
            continue
        lines += _ahead_lines(ahead_table, meta) + [""] + _spread_lines(spread_table, meta)
    return "\n".join(lines) + "\n"


def _ahead_lines(ahead_table: pd.DataFrame, meta: dict) -> list[str]:
    """The "ahead?" table of a setting: a row per condition and evaluation count."""
    strategies, others = meta["strategies"], opponents(meta)
    lines = [
        "**Ahead?** Best fitness found after each number of evaluations; against each other "
        "strategy, A12 (p_Holm): verdict:",
        "",
        _row(
            [
                "condition",
                "evaluations",
                f"generations ({' / '.join(strategies)})",
                *strategies,
                *(f"against {o}" for o in others),
            ]
        ),
        _row(["---"] * (len(strategies) + len(others) + 3)),
    ]
    for (ablate, evaluations), rows in ahead_table.groupby(["ablate", "evaluations"], sort=False):
        first = rows.iloc[0]
        cells = [labels.condition_of(meta, ablate), f"{evaluations:,}"]
        cells += [first["generations"]] + [_mean_sd_text(first, s) for s in strategies]
        cells += [_comparison_text(rows[rows["opponent"] == o].iloc[0]) for o in others]
        lines.append(_row(cells))
    return lines


def _spread_lines(spread_table: pd.DataFrame, meta: dict) -> list[str]:
    """The variance table of a setting: a row per condition."""
    strategies, others = meta["strategies"], opponents(meta)
    lines = [
        f"**Variance.** S.d. over seeds of the best fitness after {meta['common_evaluations']:,} "
        f"evaluations; against each other strategy, the ratio {DECENTRALIZED} / other "
        "(p_Holm): verdict:",
        "",
        _row(["condition", *(f"s.d. {s}" for s in strategies), *(f"against {o}" for o in others)]),
        _row(["---"] * (len(strategies) + len(others) + 1)),
    ]
    for ablate, rows in spread_table.groupby("ablate", sort=False):
        first = rows.iloc[0]
        cells = [labels.condition_of(meta, ablate)]
        cells += [_number(first.get(f"{s}_sd", np.nan)) for s in strategies]
        cells += [_comparison_text(rows[rows["opponent"] == o].iloc[0], "sd_ratio") for o in others]
        lines.append(_row(cells))
    return lines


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


def _test_columns(tests: stats.FamilyTests, i: int) -> dict[str, float | str]:
    """Comparison ``i`` of a family: ``p``, ``p_holm`` and ``untested`` (why not, or "")."""
    return {name: column[i] for name, column in tests.columns().items()}


def _verdict(
    direction: float, tests: stats.FamilyTests, i: int, words: plan.Words, opponent: str
) -> str:
    """Why comparison ``i`` was not tested, if it was not; else the plan's words for its
    direction (positive: decentralized's way) and p_Holm."""
    if tests.untested[i]:
        return tests.untested[i]
    if not np.isfinite(direction):
        return stats.CANNOT_BE_TESTED
    return words.verdict(direction, tests.p_holm[i], opponent, ALPHA)


def _row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def _number(value: float) -> str:
    return f"{value:.2f}" if np.isfinite(value) else "--"


def _comparison_text(row: pd.Series, effect: str = "a12") -> str:
    """One comparison's cell: its effect (A12, or the s.d. ratio), p_Holm and verdict, e.g.
    ``0.96 (0.032): decentralized ahead``; ``0.50: too few seeds`` where it was not tested."""
    if row["untested"]:
        return f"{_number(row[effect])}: {row['verdict']}"
    return f"{_number(row[effect])} ({labels.p_value_text(row['p_holm'])}): {row['verdict']}"


def _mean_sd_text(row: pd.Series, strategy: str) -> str:
    mean, sd = row.get(f"{strategy}_mean", np.nan), row.get(f"{strategy}_sd", np.nan)
    if not np.isfinite(mean):
        return "--"
    return f"{mean:.2f} ± {sd:.2f}" if np.isfinite(sd) else f"{mean:.2f}"


def main(argv: Sequence[str] | None = None) -> None:
    summaries, args = command_line.summaries_from_command_line(
        "python -m hexapod_ga.report.findings",
        __doc__.split("\n\n")[0],
        "findings.md to write",
        argv,
        options={
            "--anchors": {
                "nargs": "*",
                "type": int,
                "default": [],
                "help": "evaluation counts below the common count to compare at too, with a "
                "quarter and half of each (e.g. 1500 5000 for a study of 15,000)",
            }
        },
    )
    out, anchors = args.out, args.anchors
    try:
        recovery = recovery_tests.findings_section(summaries)  # the damaged settings' one claim
    except UsageError as error:
        refuse("python -m hexapod_ga.report.findings", error)
    summaries = [s for s in summaries if damage_of(s[2]) == NONE]
    study = plan.study_of(
        str(summaries[0][2]["scale"]), tuple(int(labels.legs_of(m)) for _, _, m in summaries)
    )
    parts = [
        (ahead(curves, meta, anchors, study), spread(finals, meta), meta)
        for curves, finals, meta in summaries
    ]
    text = to_markdown(parts, study) + checkpoints.to_markdown(summaries, anchors, study)
    text += leg_counts.to_markdown(leg_counts.leg_counts(summaries)) + recovery
    out.parent.mkdir(parents=True, exist_ok=True)
    runfolder.atomic_write_bytes(out, text.encode())
    print(f"wrote {out} ({'; '.join(labels.setting_label(m) for _, _, m in parts)})")


if __name__ == "__main__":
    main()
