"""The report of one made-up sweep under two engines side by side (``support.report_sweep``'s
sweep and 63 made-up MuJoCo runs): each engine's figures and the comparison's panels, a table
block per engine, and the summaries the report's commands refuse."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from support.report import (
    CELL,
    COMPARISON_STEMS,
    compile_latex,
    expected_figure_stems,
    figure_files,
    pdf_pages,
    table_blocks,
)
from support.report_sweep import (
    FEW_CONDITIONS,
    SCALE,
    fabricate_sweep,
    read_summary,
    summary_args,
    write_summary,
)
from support.workflow import SWEEP_STRATEGIES

from hexapod_ga.config import choices
from hexapod_ga.report import labels
from hexapod_ga.report.figures import fitness_figures
from hexapod_ga.report.tables import table

ENGINES = ("pybullet", "mujoco")


@pytest.fixture(scope="module")
def engine_summaries(sweep, tmp_path_factory) -> dict[str, dict[str, Path]]:
    """The summaries of the same sweep under both engines (the 63 PyBullet runs of `sweep` and 63
    made-up MuJoCo runs), each written by the aggregation's command line."""
    root = tmp_path_factory.mktemp("engines")
    runs = {"pybullet": sweep, "mujoco": fabricate_sweep(root, "mujoco")}
    return {
        engine: write_summary(runs[engine], root / "summary" / engine / SCALE, engine)
        for engine in ENGINES
    }


@pytest.fixture(scope="module")
def engines_figure_dir(tmp_path_factory) -> Path:
    """The figures command on two engines' summaries of a smaller sweep (2 conditions: the
    figures of 7 take a minute to draw; the comparison's panels are tested on 7 below)."""
    root = tmp_path_factory.mktemp("engines-figures")
    summaries = {
        engine: write_summary(
            fabricate_sweep(root, engine, FEW_CONDITIONS), root / "summary" / engine, engine
        )
        for engine in ENGINES
    }
    out = root / "figures"
    # MuJoCo's summary first: the report puts PyBullet, the reference, first all the same
    fitness_figures.main(summary_args(out, summaries["mujoco"], summaries["pybullet"]))
    return out


@pytest.fixture(scope="module")
def engines_tex(engine_summaries, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("engines-table") / "results.tex"
    table.main(summary_args(out, engine_summaries["mujoco"], engine_summaries["pybullet"]))
    return out


@pytest.mark.slow  # draws every figure of the sweep: 5-20 s
@pytest.mark.pipeline
def test_two_engines_get_their_figures_each_and_the_comparison_side_by_side(engines_figure_dir):
    stems = [*(expected_figure_stems(e, FEW_CONDITIONS) for e in ENGINES)]
    stems = [*stems[0], *stems[1], *COMPARISON_STEMS]
    assert figure_files(engines_figure_dir) == sorted(
        f"{stem}.{fmt}" for stem in stems for fmt in ("pdf", "png")
    )
    for stem in COMPARISON_STEMS:
        assert pdf_pages(engines_figure_dir / f"{stem}.pdf") == 1
        with Image.open(engines_figure_dir / f"{stem}.png") as png:
            png.verify()
            assert png.format == "PNG" and min(png.size) > 300


def test_comparison_of_final_best_has_one_panel_per_engine_with_its_own_numbers(
    engine_summaries,
):
    summaries = [read_summary(engine_summaries[engine]) for engine in ENGINES]
    fig = fitness_figures.comparison_final_best_figure(summaries)
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title().split(":")[0] for ax in panels] == ["PyBullet", "MuJoCo"]
    for ax, (_, finals, meta) in zip(panels, summaries, strict=True):
        assert f"after {meta['common_evaluations']:,} evaluations" in ax.get_title()
        # the dots of a panel are that engine's runs, one per run
        dots = np.concatenate([c.get_offsets()[:, 1] for c in ax.collections])
        np.testing.assert_allclose(np.sort(dots), np.sort(finals["best_fitness_common"]))
    footer = [t.get_text() for t in fig.texts][-1]
    # the fields both share once, then each engine's own, in the panels' order
    assert footer.startswith("fitness paper, scale") and footer.count("engine") == 2
    assert footer.index("engine pybullet") < footer.index("; engine mujoco")
    fitness_figures.plt.close(fig)


def test_comparison_of_max_fitness_has_one_row_per_engine_and_column_per_condition(
    engine_summaries,
):
    summaries = [read_summary(engine_summaries[engine]) for engine in ENGINES]
    fig = fitness_figures.comparison_max_fitness_figure(summaries)
    axes = np.array(fig.axes).reshape(len(ENGINES), len(choices.conditions(6)))
    assert axes[0, 0].get_ylabel().startswith("PyBullet")
    assert axes[1, 0].get_ylabel().startswith("MuJoCo")
    assert [ax.get_title() for ax in axes[0]] == [
        labels.condition_label(a) for a in choices.conditions(6)
    ]
    for row, (curves, _, _) in enumerate(summaries):
        ax = axes[row, choices.conditions(6).index("3")]
        line = next(ln for ln in ax.lines if ln.get_label().startswith("decentralized"))
        rows = curves[(curves["strategy"] == "decentralized") & (curves["ablate"] == "3")]
        np.testing.assert_allclose(
            line.get_ydata(), rows.groupby("evaluations")["fitness_max"].mean().to_numpy()
        )
    fitness_figures.plt.close(fig)


def test_two_engines_table_shows_each_engines_numbers_in_its_own_block(
    engines_tex, engine_summaries
):
    blocks = table_blocks(engines_tex.read_text())
    assert list(blocks) == ["PyBullet", "MuJoCo"]
    for engine, name in zip(ENGINES, blocks, strict=True):
        _, finals, _ = read_summary(engine_summaries[engine])
        grouped = finals.groupby(["ablate", "strategy"])["best_fitness_common"]
        rows = blocks[name]
        assert list(rows) == [labels.condition_label(a) for a in choices.conditions(6)]
        for ablate in choices.conditions(6):
            for i, strategy in enumerate(SWEEP_STRATEGIES):
                match = CELL.fullmatch(rows[labels.condition_label(ablate)][2 * i])
                values = grouped.get_group((ablate, strategy))
                assert match and match["mean"] == f"{values.mean():.2f}"
                assert match["sd"] == f"{values.std(ddof=1):.2f}"
    # the made-up engines differ, so a block holding the other engine's numbers would fail above
    assert blocks["PyBullet"] != blocks["MuJoCo"]


@pytest.mark.system  # pdflatex
def test_two_engines_table_caption_names_both_and_compiles(engines_tex, tmp_path):
    tex = engines_tex.read_text()
    caption = re.search(r"\\caption\{(.*)\}\n\\label", tex, re.S).group(1)
    for words in ("under PyBullet and MuJoCo", "conditions of each engine"):
        assert words in caption, words
    # what the engines share, once: the blocks' names say which engine each is
    assert "Fitness paper, scale demo" in caption and caption.count("scale demo") == 1
    out = compile_latex(engines_tex, tmp_path)
    assert out.returncode == 0, out.stdout[-3000:]
    assert "Overfull \\hbox" not in out.stdout


@pytest.mark.parametrize("module", [fitness_figures, table])
def test_report_command_lines_refuse_summaries_that_do_not_pair_up(
    module, engine_summaries, tmp_path, capsys
):
    pybullet, mujoco = engine_summaries["pybullet"], engine_summaries["mujoco"]
    short = summary_args(tmp_path / "out", pybullet, mujoco)
    short.remove(str(mujoco["meta"]))
    with pytest.raises(SystemExit):
        module.main(short)
    said = capsys.readouterr().err
    assert (
        "one curves, finals and meta file per setting (engine and fitness): got 2, 2 and 1" in said
    )
    with pytest.raises(SystemExit):
        module.main(summary_args(tmp_path / "out", pybullet, pybullet))
    assert "two summaries of one engine and fitness" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
