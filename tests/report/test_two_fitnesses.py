"""The report of one engine's made-up sweep under two fitnesses side by side: each fitness's
figures and the comparison's panels, and a table block per fitness."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from support.report import (
    CELL,
    FITNESS_COMPARISON_STEMS,
    expected_figure_stems,
    figure_files,
    pdf_pages,
    table_blocks,
)
from support.report_sweep import (
    ENGINE,
    FEW_CONDITIONS,
    fabricate_sweep,
    read_summary,
    summary_args,
    write_summary,
)
from support.workflow import SWEEP_STRATEGIES

from hexapod_ga.report import labels
from hexapod_ga.report.figures import fitness_figures
from hexapod_ga.report.tables import table

FITNESSES = ("paper", "walking")


@pytest.fixture(scope="module")
def fitness_report(tmp_path_factory) -> tuple[Path, Path, dict[str, dict[str, Path]]]:
    """Figures and table of one engine's sweep under both fitnesses (2 conditions), the walking
    summary given first; and the summaries."""
    root = tmp_path_factory.mktemp("fitnesses")
    summaries = {
        fitness: write_summary(
            fabricate_sweep(root, ENGINE, FEW_CONDITIONS, fitness),
            root / "summary" / ENGINE / fitness,
            ENGINE,
            fitness,
        )
        for fitness in FITNESSES
    }
    out, tex = root / "figures", root / "results.tex"
    fitness_figures.main(summary_args(out, summaries["walking"], summaries["paper"]))
    table.main(summary_args(tex, summaries["walking"], summaries["paper"]))
    return out, tex, summaries


@pytest.mark.slow  # draws every figure of two settings
@pytest.mark.pipeline
def test_two_fitnesses_get_their_figures_each_and_the_comparison_side_by_side(fitness_report):
    out, _, summaries = fitness_report
    stems = [
        stem
        for fitness in FITNESSES
        for stem in expected_figure_stems(ENGINE, FEW_CONDITIONS, fitness)
    ]
    assert figure_files(out) == sorted(
        f"{stem}.{fmt}" for stem in [*stems, *FITNESS_COMPARISON_STEMS] for fmt in ("pdf", "png")
    )
    for stem in FITNESS_COMPARISON_STEMS:
        assert pdf_pages(out / f"{stem}.pdf") == 1
    read = [read_summary(summaries[fitness]) for fitness in FITNESSES]
    fig = fitness_figures.comparison_final_best_figure(read)
    panels = [ax for ax in fig.axes if ax.get_title()]
    # one engine: the panels are named by their fitness only, the paper's first
    assert [ax.get_title().split(":")[0] for ax in panels] == ["paper fitness", "walking fitness"]
    for ax, (_, finals, _) in zip(panels, read, strict=True):
        dots = np.concatenate([c.get_offsets()[:, 1] for c in ax.collections])
        np.testing.assert_allclose(np.sort(dots), np.sort(finals["best_fitness_common"]))
    footer = [t.get_text() for t in fig.texts][-1].splitlines()
    # what the settings share, once; then what each has of its own
    assert footer[0].startswith("engine pybullet, scale") and "fitness" not in footer[0]
    assert footer[-1] == "fitness paper; fitness walking"
    fitness_figures.plt.close(fig)
    fig = fitness_figures.comparison_max_fitness_figure(read)
    rows = np.array(fig.axes).reshape(len(FITNESSES), len(FEW_CONDITIONS))
    assert [row[0].get_ylabel().split("\n")[0] for row in rows] == [
        "paper fitness",
        "walking fitness",
    ]
    fitness_figures.plt.close(fig)


def test_two_fitnesses_table_shows_each_fitnesss_numbers_in_its_own_block(fitness_report):
    _, tex, summaries = fitness_report
    text = tex.read_text()
    blocks = table_blocks(text)
    assert list(blocks) == ["paper fitness", "walking fitness"]
    for fitness, name in zip(FITNESSES, blocks, strict=True):
        _, finals, _ = read_summary(summaries[fitness])
        grouped = finals.groupby(["ablate", "strategy"])["best_fitness_common"]
        for ablate in FEW_CONDITIONS:
            for i, strategy in enumerate(SWEEP_STRATEGIES):
                match = CELL.fullmatch(blocks[name][labels.condition_label(ablate)][2 * i])
                values = grouped.get_group((ablate, strategy))
                assert match and match["mean"] == f"{values.mean():.2f}"
    assert blocks["paper fitness"] != blocks["walking fitness"]
    caption = re.search(r"\\caption\{(.*)\}\n\\label", text, re.S).group(1)
    assert "under paper fitness and walking fitness" in caption
    assert "Engine pybullet, scale demo" in caption and caption.count("scale demo") == 1
