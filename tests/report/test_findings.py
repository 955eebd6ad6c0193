"""The findings (hexapod_ga.report.findings): the paper's two claims put to a sweep's summaries.

Exact numbers on made-up summaries, where the answer is known; agreement with results.tex on an
aggregated synthetic sweep; the Markdown, the command line and the figure.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from scipy import stats as scipy_stats
from support import fabricate
from support.workflow import SWEEP_STRATEGIES

from hexapod_ga.report import findings, labels
from hexapod_ga.report.figures import lead
from hexapod_ga.report.statistics import stats
from hexapod_ga.report.summaries import aggregate
from hexapod_ga.report.tables import table

CONDITIONS = ("none", "1")
SEEDS = tuple(range(5))
STEP = 50  # evaluations per effective generation
SEPARATED = ([5.0, 6, 7, 8, 9], [1.0, 2, 3, 4, 4.5])
TIGHT_WIDE = ([5.0, 5.01, 4.99, 5.0, 5.02], [1.0, 9.0, 3.0, 7.0, 5.0])


def made_up_summary(
    finals_by_cell: dict[tuple[str, str], list[float]], common: int = 600
) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """Curves, finals and meta whose best-so-far of run ``i`` of a cell grows linearly to the
    cell's ``i``-th value at ``common`` evaluations (so at half the count it is half of it)."""
    curve_rows, final_rows = [], []
    for (strategy, ablate), values in finals_by_cell.items():
        for seed, value in enumerate(values):
            for k in range(1, common // STEP + 1):
                evaluations = k * STEP
                curve_rows.append(
                    {
                        "engine": "pybullet",
                        "fitness": "paper",
                        "strategy": strategy,
                        "ablate": ablate,
                        "seed": seed,
                        "effective_generation": k - 1,
                        "evaluations": evaluations,
                        "fitness_mean": value / 2,
                        "fitness_max": value * evaluations / common,
                        "best_so_far": value * evaluations / common,
                    }
                )
            final_rows.append(
                {
                    "engine": "pybullet",
                    "fitness": "paper",
                    "strategy": strategy,
                    "ablate": ablate,
                    "seed": seed,
                    "best_fitness_common": value,
                }
            )
    strategies = labels.ordered([s for s, _ in finals_by_cell], labels.STRATEGIES)
    conditions = labels.ordered([a for _, a in finals_by_cell], labels.CONDITIONS)
    meta = {
        "engine": "pybullet",
        "fitness": "paper",
        "scale": "study",
        "budget": common,
        "window": 4.16,
        "effective_generation": STEP,
        "common_evaluations": common,
        "common_generations": common // STEP,
        "strategies": strategies,
        "conditions": conditions,
        "seeds": list(range(max(len(v) for v in finals_by_cell.values()))),
    }
    return pd.DataFrame(curve_rows), pd.DataFrame(final_rows), meta


def cells(dec: list[float], coev: list[float]) -> dict[tuple[str, str], list[float]]:
    """The same decentralized and coev values under both conditions."""
    return {
        (strategy, ablate): values
        for ablate in CONDITIONS
        for strategy, values in (("decentralized", dec), ("coev", coev))
    }


@pytest.mark.parametrize(
    ("common", "expected"),
    [(3000, [750, 1500, 3000]), (600, [150, 300, 600]), (500, [100, 250, 500]), (50, [50])],
)
def test_checkpoints_are_fractions_of_the_common_count_on_whole_generations(common, expected):
    meta = {"common_evaluations": common, "effective_generation": STEP}
    assert findings.checkpoint_evaluations(meta) == expected


def test_five_runs_all_ahead_under_two_conditions_are_ahead_after_holm():
    curves, _, meta = made_up_summary(cells([5, 6, 7, 8, 9], [1, 2, 3, 4, 4.5]))
    result = findings.ahead(curves, meta)
    assert len(result) == len(CONDITIONS) * 3
    assert (result["a12"] == 1.0).all()
    # the exact two-sided p of 5 against 5 separated runs is 2 / C(10, 5) = 2/252; Holm over
    # the plan's families: the 2 conditions at the common count, the 2 early checkpoints times
    # the 2 conditions before it
    np.testing.assert_allclose(result["p"], 2 / 252)
    final = result["evaluations"] == meta["common_evaluations"]
    np.testing.assert_allclose(result.loc[final, "p_holm"], 4 / 252)
    np.testing.assert_allclose(result.loc[~final, "p_holm"], 8 / 252)
    assert (result["verdict"] == "decentralized ahead").all()
    half = result[(result["evaluations"] == 300) & (result["ablate"] == "none")].iloc[0]
    assert half["decentralized_mean"] == pytest.approx(3.5)  # half of mean(5..9)
    assert half["coev_sd"] == pytest.approx(np.std([1, 2, 3, 4, 4.5], ddof=1) / 2)


def test_behind_is_named_and_overlap_cannot_tell():
    behind = findings.ahead(*made_up_summary(cells([1, 2, 3, 4, 4.5], [5, 6, 7, 8, 9]))[::2])
    assert (behind["a12"] == 0.0).all() and (behind["verdict"] == "coev ahead").all()
    overlap = findings.ahead(*made_up_summary(cells([1, 3, 5, 7, 9], [2, 4, 6, 8, 10]))[::2])
    assert (overlap["verdict"] == "cannot tell").all()
    assert (overlap["p_holm"] > 0.05).all()


def test_spread_names_the_strategy_that_varies_less_only_when_the_test_says_so():
    tight = [5.0, 5.01, 4.99, 5.0, 5.02]
    wide = [1.0, 9.0, 3.0, 7.0, 5.0]
    _, finals, meta = made_up_summary(cells(tight, wide))
    result = findings.spread(finals, meta)
    assert list(result["ablate"]) == list(CONDITIONS)
    assert result["sd_ratio"].iloc[0] == pytest.approx(np.std(tight, ddof=1) / np.std(wide, ddof=1))
    p = scipy_stats.levene(tight, wide, center="median").pvalue
    np.testing.assert_allclose(result["p_holm"], min(1.0, 2 * p))
    assert (result["verdict"] == "decentralized varies less").all()
    _, finals, meta = made_up_summary(cells(wide, tight))
    assert (findings.spread(finals, meta)["verdict"] == "decentralized varies more").all()
    _, finals, meta = made_up_summary(cells([1.0, 2, 3, 4, 5], [2.0, 3, 4, 5, 6.5]))
    assert (findings.spread(finals, meta)["verdict"] == "cannot tell").all()


@pytest.mark.parametrize("seeds", [2, 5])
def test_findings_give_a_verdict_only_where_the_seeds_support_it(seeds):
    dec, coev = (values[:seeds] for values in SEPARATED)
    curves, finals, meta = made_up_summary(cells(dec, coev))
    ahead = findings.ahead(curves, meta)
    spread = findings.spread(finals, meta)
    if seeds == 2:
        assert (ahead["verdict"] == stats.TOO_FEW_SEEDS).all()
        assert (spread["verdict"] == stats.TOO_FEW_SEEDS).all()
        assert ahead["p_holm"].isna().all() and spread["p_holm"].isna().all()
    else:
        assert (ahead["verdict"] == "decentralized ahead").all()
        assert spread["untested"].eq("").all() and spread["p_holm"].notna().all()
    text = findings.to_markdown([(ahead, spread, meta)])
    assert ("<0.001" in text or "0.016" in text) == (seeds == 5)


def test_a_variance_verdict_from_two_seeds_fails():
    tight, wide = ([v[0], v[-1]] for v in TIGHT_WIDE)
    _, finals, meta = made_up_summary(cells(tight, wide))
    verdicts = findings.spread(finals, meta)["verdict"]
    assert not verdicts.isin(["decentralized varies less", "decentralized varies more"]).any()
    assert (verdicts == stats.TOO_FEW_SEEDS).all()
    _, finals, meta = made_up_summary(cells(*TIGHT_WIDE))
    assert (findings.spread(finals, meta)["verdict"] == "decentralized varies less").all()


@pytest.mark.parametrize("seeds", [2, 5])
def test_results_table_prints_a_p_value_only_where_the_seeds_support_it(seeds):
    dec, coev = (values[:seeds] for values in SEPARATED)
    curves, finals, meta = made_up_summary(cells(dec, coev))
    numbers = table.results(curves, finals, meta)
    if seeds == 2:
        assert numbers["p_holm"].isna().all()
        assert (numbers["untested"] == stats.TOO_FEW_SEEDS).all()
    else:
        np.testing.assert_allclose(numbers["p_holm"], 4 / 252)
        assert (numbers["untested"] == "").all()
    assert (numbers["a12"] == 1.0).all()  # the effect size is an estimate, shown at any n


# -- on an aggregated synthetic sweep ------------------------------------------------------


@pytest.fixture(scope="module")
def summary(tmp_path_factory):
    """3 strategies x 2 conditions x 5 seeds of made-up logs, aggregated as the pipeline does."""
    root = tmp_path_factory.mktemp("sweep")
    runs = [
        fabricate.fabricate_run(
            root / strategy / f"ablate-{ablate}" / f"seed-{seed}",
            strategy,
            ablate,
            seed,
            scale="demo",
            budget=600,
            window=4.16,
        )
        for strategy in SWEEP_STRATEGIES
        for ablate in CONDITIONS
        for seed in SEEDS
    ]
    result = aggregate.aggregate(runs, "demo")
    return result.curves, result.finals, result.meta


def test_anchor_counts_add_a_quarter_half_and_all_of_each_below_the_common_count():
    meta = {"common_evaluations": 15000, "effective_generation": STEP}
    assert findings.checkpoint_evaluations(meta, anchors=(1500, 5000, 20000)) == [
        350,
        750,
        1250,
        1500,
        2500,
        3750,
        5000,
        7500,
        15000,
    ]


def test_at_the_whole_count_the_findings_are_the_results_tables_numbers(summary):
    curves, finals, meta = summary
    found = findings.ahead(curves, meta)
    at_the_end = (found["evaluations"] == meta["common_evaluations"]) & (
        found["opponent"] == "coev"
    )
    found = found[at_the_end].reset_index(drop=True)
    results = table.results(curves, finals, meta)
    for column in ["a12", "p", "p_holm"] + [
        f"{s}_{k}" for s in meta["strategies"] for k in ("mean", "sd", "n")
    ]:
        np.testing.assert_array_equal(found[column], results[column], err_msg=column)
    spread = findings.spread(finals, meta)
    spread = spread[spread["opponent"] == "coev"].reset_index(drop=True)
    for strategy in meta["strategies"]:
        np.testing.assert_array_equal(spread[f"{strategy}_sd"], results[f"{strategy}_sd"])


def test_an_early_checkpoint_is_recomputed_from_the_curves_by_hand(summary):
    curves, _, meta = summary
    found = findings.ahead(curves, meta)
    found = found[found["opponent"] == "coev"]
    early = findings.checkpoint_evaluations(meta)[:2]
    assert early == [100, 250]  # a quarter and a half of 500, the common count, on whole 50s
    raw = []
    for evaluations in early:
        for ablate in CONDITIONS:
            at = curves[(curves["evaluations"] == evaluations) & (curves["ablate"] == ablate)]
            dec = at.loc[at["strategy"] == "decentralized", "best_so_far"].to_numpy()
            coev = at.loc[at["strategy"] == "coev", "best_so_far"].to_numpy()
            assert dec.size == coev.size == len(SEEDS)
            raw.append(scipy_stats.mannwhitneyu(dec, coev, method="exact").pvalue)
            row = found[(found["evaluations"] == evaluations) & (found["ablate"] == ablate)]
            assert row.iloc[0]["decentralized_mean"] == pytest.approx(dec.mean())
            assert row.iloc[0]["a12"] == pytest.approx(
                np.mean([(a > b) + 0.5 * (a == b) for a in dec for b in coev])
            )
            # coev's generation of 300 gaits (250 with a leg disabled) against 50
            per_coev = 300 if ablate == "none" else 250
            assert row.iloc[0]["generations"].split(" / ")[:2] == [
                str(evaluations // 50),
                str(evaluations // per_coev),
            ]
    # the early family: both checkpoints times both conditions, Holm over the four
    holm = np.minimum(1.0, np.maximum.accumulate(np.sort(raw) * [4, 3, 2, 1]))
    adjusted = found.loc[found["evaluations"].isin(early), "p_holm"]
    np.testing.assert_allclose(sorted(adjusted), holm)


def test_markdown_has_a_row_per_condition_and_checkpoint_and_per_condition(summary):
    curves, finals, meta = summary
    text = findings.to_markdown(
        [(findings.ahead(curves, meta), findings.spread(finals, meta), meta)]
    )
    assert text.count("\n## ") == 1 and labels.setting_label(meta) in text
    assert labels.provenance(meta) in text
    rows = [line for line in text.splitlines() if line.startswith("| all legs working")]
    assert len(rows) == 3 + 1  # three checkpoints, one variance row
    assert rows[0].split(" | ")[1] == "100"
    # 3 strategies, against coev and against centralized
    # the generations of each strategy beside the evaluations
    assert rows[0].split(" | ")[2] == "2 / 0 / 2"
    assert [line.count("|") for line in rows] == [9, 9, 9, 7]
    assert "against coev" in text and "against centralized" in text


def test_command_line_writes_the_file_and_refuses_unmatched_summaries(summary, tmp_path, capsys):
    curves, finals, meta = summary
    paths = {"curves": tmp_path / "curves.parquet", "finals": tmp_path / "finals.parquet"}
    curves.to_parquet(paths["curves"])
    finals.to_parquet(paths["finals"])
    (tmp_path / "meta.json").write_text(json.dumps(meta))
    out = tmp_path / "reports" / "findings.md"
    args = ["--curves", str(paths["curves"]), "--finals", str(paths["finals"])]
    findings.main([*args, "--meta", str(tmp_path / "meta.json"), "--out", str(out)])
    assert out.read_text().startswith("# Findings")
    assert sorted(p.name for p in out.parent.iterdir()) == ["findings.md"]
    with pytest.raises(SystemExit) as stopped:
        findings.main(
            [*args, str(paths["finals"]), "--meta", str(tmp_path / "meta.json"), "--out", str(out)]
        )
    assert stopped.value.code == 2
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert "one curves, finals and meta file per setting" in error


def test_figure_draws_a12_and_the_spread_of_each_condition(summary):
    curves, _, meta = summary
    fig = lead.comparison_figure(curves, meta)
    axes = np.array(fig.axes).reshape(2, len(CONDITIONS))
    line = axes[0, 0].get_lines()[0]  # the A12 curve (the 0.5 line comes after)
    at = curves[(curves["ablate"] == "none") & (curves["evaluations"] == 300)]
    dec = at.loc[at["strategy"] == "decentralized", "best_so_far"].to_numpy()
    coev = at.loc[at["strategy"] == "coev", "best_so_far"].to_numpy()
    index = list(line.get_xdata()).index(300 / STEP)
    assert line.get_ydata()[index] == pytest.approx(
        np.mean([(a > b) + 0.5 * (a == b) for a in dec for b in coev])
    )
    assert len(axes[1, 0].get_lines()) == len(meta["strategies"])
    sd = axes[1, 0].get_lines()[0].get_ydata()[index]
    assert sd == pytest.approx(dec.std(ddof=1))


def test_the_figure_of_one_condition_holds_its_legend_and_footer(summary):
    """A study of one condition (the budget study's): nothing is drawn outside the figure."""
    from hexapod_ga.report.figures import fitness_figures

    curves, _, meta = summary
    one = {**meta, "conditions": ["none"]}
    fig = fitness_figures.decentralized_vs_others_figure(curves[curves["ablate"] == "none"], one)
    fig.canvas.draw()
    drawn = fig.get_tightbbox(fig.canvas.get_renderer())
    whole = fig.bbox_inches
    assert drawn.x0 >= whole.x0 - 0.01 and drawn.x1 <= whole.x1 + 0.01, (drawn, whole)
    assert drawn.y0 >= whole.y0 - 0.01 and drawn.y1 <= whole.y1 + 0.01, (drawn, whole)
