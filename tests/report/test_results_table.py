"""The results table of one setting's made-up summary (hexapod_ga.report.tables.table,
``support.report_sweep``): its cells, tests and convergence recomputed from the summary, its
caption, and that it compiles."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from support.report import CELL, compile_latex, table_rows
from support.report_sweep import summary_args

from hexapod_ga.config import choices
from hexapod_ga.report import labels
from hexapod_ga.report.tables import table


@pytest.fixture(scope="module")
def results_tex(summary_files, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("table") / "results.tex"
    table.main(summary_args(out, summary_files))
    return out


def test_table_cells_equal_mean_and_sd_recomputed_from_finals(results_tex, summary):
    _, finals, meta = summary
    rows = table_rows(results_tex.read_text())
    assert list(rows) == [labels.condition_label(a) for a in choices.conditions(6)]
    grouped = finals.groupby(["ablate", "strategy"])["best_fitness_common"]
    for ablate in choices.conditions(6):
        cells = rows[labels.condition_label(ablate)]
        means = {}
        for i, strategy in enumerate(meta["strategies"]):
            match = CELL.fullmatch(cells[2 * i])
            assert match, cells[2 * i]
            values = grouped.get_group((ablate, strategy))
            assert match["mean"] == f"{values.mean():.2f}"
            assert match["sd"] == f"{values.std(ddof=1):.2f}"
            means[strategy] = float(match["mean"])
        best = max(means.values())
        for i, strategy in enumerate(meta["strategies"]):
            assert (r"\mathbf" in cells[2 * i]) == (means[strategy] == best)


def test_table_prints_no_p_value_that_three_seeds_over_seven_conditions_cannot_support(
    results_tex, summary
):
    # 3 against 3 seeds: the smallest two-sided p is 2/20; Holm over 7 conditions makes it 0.7
    _, finals, _ = summary
    text = results_tex.read_text()
    rows = table_rows(text)
    for ablate in choices.conditions(6):
        dec = finals[(finals["strategy"] == "decentralized") & (finals["ablate"] == ablate)]
        coev = finals[(finals["strategy"] == "coev") & (finals["ablate"] == ablate)]
        x, y = dec["best_fitness_common"].to_numpy(), coev["best_fitness_common"].to_numpy()
        cells = rows[labels.condition_label(ablate)]
        assert cells[-2] == "--"
        assert cells[-1] == f"{np.mean([(a > b) + 0.5 * (a == b) for a in x for b in y]):.2f}"
    assert "not tested, too few seeds" in " ".join(text.split())


def test_table_convergence_is_where_the_mean_best_so_far_reaches_90_percent(results_tex, summary):
    curves, _, meta = summary
    rows = table_rows(results_tex.read_text())
    for ablate in ("none", "3"):
        for i, strategy in enumerate(meta["strategies"]):
            one = curves[(curves["strategy"] == strategy) & (curves["ablate"] == ablate)]
            mean = one[one["evaluations"] <= 500].groupby("evaluations")["best_so_far"].mean()
            first = next(e for e, v in mean.items() if v >= 0.9 * mean.iloc[-1])
            assert rows[labels.condition_label(ablate)][2 * i + 1] == f"{first // 50}"


def test_table_caption_states_scale_seeds_budget_window_and_the_90_percent_rule(results_tex):
    tex = results_tex.read_text()
    caption = re.search(r"\\caption\{(.*)\}\n\\label", tex, re.S).group(1)
    for words in (
        "Engine pybullet, fitness paper, scale demo",
        "3 seeds (0--2)",
        "budget 600 evaluations",
        "window 5 s",
        "90\\,\\%",
        "Holm",
        "Mann--Whitney",
        "Vargha--Delaney",
        "500 evaluations",
    ):
        assert words in caption, words


def test_table_without_coev_has_no_test_columns(summary):
    curves, finals, meta = summary
    meta = dict(meta, strategies=["decentralized", "centralized"])
    tex = table.to_latex([(table.results(curves, finals, meta), meta)])
    assert "Mann" not in tex and r"A_{12}" not in tex
    assert r"\begin{tabular}{lrrrr}" in tex


@pytest.mark.system  # pdflatex
def test_results_tex_compiles_with_pdflatex_in_a_minimal_document(results_tex, tmp_path):
    out = compile_latex(results_tex, tmp_path)
    assert out.returncode == 0, out.stdout[-3000:]
    assert (tmp_path / "doc.pdf").read_bytes().startswith(b"%PDF")
    assert "Overfull \\hbox" not in out.stdout


def test_one_engines_table_has_no_engine_blocks(results_tex):
    tex = results_tex.read_text()
    assert r"\textbf{PyBullet}" not in tex and "MuJoCo" not in tex
    assert len(table_rows(tex)) == len(choices.conditions(6))
