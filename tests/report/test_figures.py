"""The figures of one setting's made-up summary (hexapod_ga.report.figures.fitness_figures,
``support.report_sweep``): every one a PDF and a PNG, drawn again byte for byte, and their
titles, footers, colours and curves."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from support.report import (
    DAMAGED_META,
    edges_drawn_on,
    expected_figure_stems,
    figure_files,
    overlapping_texts,
    pdf_pages,
)
from support.report_sweep import ENGINE, FITNESS, summary_args
from support.workflow import SWEEP_STRATEGIES

from hexapod_ga.config import robot
from hexapod_ga.report import labels
from hexapod_ga.report.figures import fitness_figures, provenance


@pytest.fixture(scope="module")
def figure_dir(summary_files, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("figures") / "figures"
    fitness_figures.main(summary_args(out, summary_files))
    return out


@pytest.mark.slow  # draws every figure of the sweep: 5-20 s
@pytest.mark.pipeline
def test_every_figure_is_written_as_a_pdf_and_a_png(figure_dir):
    stems = expected_figure_stems()
    assert len(stems) == 17  # 7 conditions x (mean, max), the grid, final best, dec vs coev
    # one engine: its folder only, no comparison
    assert figure_files(figure_dir) == sorted(
        f"{stem}.{fmt}" for stem in stems for fmt in ("pdf", "png")
    )
    for stem in stems:
        pdf = figure_dir / f"{stem}.pdf"
        assert pdf.read_bytes().startswith(b"%PDF")
        assert pdf_pages(pdf) == 1
        with Image.open(figure_dir / f"{stem}.png") as png:
            png.verify()
            assert png.format == "PNG" and png.size[0] > 300


@pytest.mark.slow  # draws every figure of the sweep: 5-20 s
@pytest.mark.pipeline
def test_figures_are_reproducible_byte_for_byte(summary, figure_dir, tmp_path):
    curves, finals, meta = summary
    meta = dict(meta, conditions=["2"])
    fitness_figures.write_figures([(curves, finals, meta)], tmp_path)
    for name in ("max-fitness_ablate-2.pdf", "max-fitness_ablate-2.png"):
        here, there = (folder / ENGINE / FITNESS / name for folder in (tmp_path, figure_dir))
        assert here.read_bytes() == there.read_bytes()


def test_condition_figure_names_the_leg_and_states_its_provenance(summary):
    curves, _, meta = summary
    fig = fitness_figures.condition_figure(curves, "2", "fitness_max", meta)
    assert fig.get_suptitle().replace("\n", " ") == (
        "Maximum fitness over time in PyBullet, paper fitness "
        f"({robot.mantis().leg_label(2)} disabled)"
    )
    footer = " ".join(t.get_text() for t in fig.texts)
    assert "engine pybullet, fitness paper, scale demo" in footer and "3 seeds" in footer
    assert "budget 600 evaluations" in footer and "window 5 s" in footer
    fitness_figures.plt.close(fig)


LEG_METAS = [
    {"engine": "pybullet", "fitness": "walking", "scale": "study", "seeds": [0, 1, 2, 3, 4],
     "budget": budget, "window": 4.16, **({} if legs == 6 else {"legs": legs})}
    for legs, budget in ((4, 1600), (6, 1500), (8, 1600))
]  # fmt: skip


def test_settings_drawn_together_share_one_provenance_and_each_names_its_own_fields():
    shared, *own = labels.provenance_groups(LEG_METAS)
    assert shared == [
        "engine pybullet", "fitness walking", "scale study", "5 seeds (0-4)", "window 4.16 s"
    ]  # fmt: skip
    assert own == [
        ["budget 1,600 evaluations per run", "4 legs"],
        ["budget 1,500 evaluations per run", "6 legs"],  # named, as the others are
        ["budget 1,600 evaluations per run", "8 legs"],
    ]
    assert labels.provenance_groups(LEG_METAS[1:2]) == [labels.provenance(LEG_METAS[1]).split(", ")]


def test_a_tables_provenance_gives_the_shared_fields_once_and_each_settings_others():
    assert labels.provenance_sentence(LEG_METAS) == (
        "Engine pybullet, fitness walking, scale study, 5 seeds (0--4), window 4.16 s; "
        "4 legs: budget 1,600 evaluations per run; 6 legs: budget 1,500 evaluations per run; "
        "8 legs: budget 1,600 evaluations per run."
    )  # the leg count names each block: not said again
    same_budget = [{**meta, "budget": 1500} for meta in LEG_METAS]
    assert labels.provenance_sentence(same_budget) == (
        "Engine pybullet, fitness walking, scale study, 5 seeds (0--4), budget 1,500 "
        "evaluations per run, window 4.16 s."
    )
    one = labels.provenance(LEG_METAS[0]).replace("-", "--")
    assert labels.provenance_sentence(LEG_METAS[:1]) == f"{one[0].upper()}{one[1:]}."


@pytest.mark.parametrize("width", [4.0, 6.0, 9.6])
def test_a_footer_is_broken_between_fields_into_lines_the_figure_holds(width):
    fig = fitness_figures.plt.figure(figsize=(width, 4), layout="constrained")
    provenance.provenance_footer(fig, *LEG_METAS)
    (footer,) = fig.texts
    renderer = fig.canvas.get_renderer()
    lines = footer.get_text().splitlines()
    assert len(lines) >= 2 and lines[-1].endswith("8 legs")
    for line in lines:
        probe = fig.text(0, 0, line, fontsize="small")
        assert probe.get_window_extent(renderer).width <= fig.bbox.width
        probe.remove()
    # no field is broken: every line ends at a field's end
    fields = {f for group in labels.provenance_groups(LEG_METAS) for f in group}
    assert all(line.rstrip(",;").split(", ")[-1].split("; ")[-1] in fields for line in lines)
    fitness_figures.plt.close(fig)


def test_each_strategy_keeps_its_colour_in_every_figure(summary):
    curves, _, meta = summary
    for ablate, column in (("none", "fitness_mean"), ("4", "fitness_max")):
        fig = fitness_figures.condition_figure(curves, ablate, column, meta)
        colours = {
            line.get_label().split(" (n=")[0]: line.get_color() for line in fig.axes[0].lines
        }
        assert colours == {s: labels.STRATEGY_COLOURS[s] for s in SWEEP_STRATEGIES}
        assert len(set(colours.values())) == len(colours)  # and no two strategies share one
        fitness_figures.plt.close(fig)


def test_curves_are_the_mean_over_seeds_against_effective_generations(summary):
    curves, _, meta = summary
    fig = fitness_figures.condition_figure(curves, "none", "fitness_max", meta)
    line = next(ln for ln in fig.axes[0].lines if ln.get_label().startswith("coev"))
    rows = curves[(curves["strategy"] == "coev") & (curves["ablate"] == "none")]
    expected = rows.groupby("evaluations")["fitness_max"].mean()
    np.testing.assert_allclose(line.get_xdata(), expected.index / 50)
    np.testing.assert_allclose(line.get_ydata(), expected.to_numpy())
    fitness_figures.plt.close(fig)


@pytest.mark.parametrize("conditions", [["none"], ["none", "0", "1", "2"], None])
def test_no_title_label_legend_or_footer_runs_off_a_figure(summary, conditions):
    curves, finals, meta = summary
    meta = dict(meta, **DAMAGED_META, conditions=conditions or meta["conditions"])
    figures = [
        fitness_figures.condition_figure(curves, "none", "fitness_mean", meta),
        fitness_figures.summary_grid(curves, meta),
        fitness_figures.final_best_figure(finals, meta),
    ]
    for fig in figures:
        assert edges_drawn_on(fig) == []
        assert overlapping_texts(fig) == []
        fitness_figures.plt.close(fig)
