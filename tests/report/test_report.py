"""The report on synthetic run folders: aggregation, statistics, figures and the results table,
for one setting and for two side by side (two engines, two fitnesses)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from PIL import Image
from support import fabricate
from support.report import (
    CELL,
    COMPARISON_STEMS,
    FITNESS_COMPARISON_STEMS,
    compile_latex,
    expected_figure_stems,
    figure_files,
    pdf_pages,
    table_blocks,
    table_rows,
)
from support.workflow import SWEEP_STRATEGIES

from hexapod_ga.config import choices, robot
from hexapod_ga.report import aggregate, figures, labels, stats, table
from hexapod_ga.runfolder import atomic, layout

SEEDS = (0, 1, 2)
BUDGET = 600  # decentralized, centralized and coev end at 600; coev with a leg disabled at 500
WINDOW = 5.0
SCALE = "demo"
ENGINE = "pybullet"
FITNESS = "paper"


def run_dir(
    root: Path, strategy: str, ablate: str, seed: int, engine: str = ENGINE, fitness: str = FITNESS
) -> Path:
    return root / "runs" / engine / fitness / SCALE / strategy / f"ablate-{ablate}" / f"seed-{seed}"


def fabricate_sweep(
    root: Path,
    engine: str = ENGINE,
    conditions: tuple[str, ...] = choices.conditions(6),
    fitness: str = FITNESS,
) -> list[Path]:
    return [
        fabricate.fabricate_run(
            run_dir(root, strategy, ablate, seed, engine, fitness),
            strategy,
            ablate,
            seed,
            scale=SCALE,
            budget=BUDGET,
            window=WINDOW,
            engine=engine,
            fitness=fitness,
        )
        for strategy in SWEEP_STRATEGIES
        for ablate in conditions
        for seed in SEEDS
    ]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> list[Path]:
    """63 complete synthetic runs: 3 strategies x 7 conditions x 3 seeds."""
    return fabricate_sweep(tmp_path_factory.mktemp("sweep"))


def write_summary(
    runs: list[Path], out: Path, engine: str = ENGINE, fitness: str = FITNESS
) -> dict[str, Path]:
    """The summary of one setting's runs, written by the aggregation's command line."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        name: out / f"{name}.{ext}"
        for name, ext in (("curves", "parquet"), ("finals", "parquet"), ("meta", "json"))
    }
    aggregate.main(
        [
            "--engine",
            engine,
            "--fitness",
            fitness,
            "--scale",
            SCALE,
            "--curves",
            str(paths["curves"]),
            "--finals",
            str(paths["finals"]),
            "--meta",
            str(paths["meta"]),
            *map(str, runs),
        ]
    )
    return paths


@pytest.fixture(scope="module")
def summary_files(sweep, tmp_path_factory) -> dict[str, Path]:
    """The summary written by the aggregation's command line."""
    return write_summary(sweep, tmp_path_factory.mktemp("summary"))


def read_summary(files: dict[str, Path]) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    return (
        pd.read_parquet(files["curves"]),
        pd.read_parquet(files["finals"]),
        json.loads(files["meta"].read_text()),
    )


@pytest.fixture(scope="module")
def summary(summary_files):
    return read_summary(summary_files)


def summary_args(out: Path, *summaries: dict[str, Path]) -> list[str]:
    """The command line the report steps share: the summary files of each setting (one
    ``--curves``, ``--finals``, ``--meta`` list each) and an output."""
    return [
        *("--curves", *(str(files["curves"]) for files in summaries)),
        *("--finals", *(str(files["finals"]) for files in summaries)),
        *("--meta", *(str(files["meta"]) for files in summaries)),
        *("--out", str(out)),
    ]


@pytest.fixture(scope="module")
def figure_dir(summary_files, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("figures") / "figures"
    figures.main(summary_args(out, summary_files))
    return out


@pytest.fixture(scope="module")
def results_tex(summary_files, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("table") / "results.tex"
    table.main(summary_args(out, summary_files))
    return out


# -- aggregation ----------------------------------------------------------------------------
def test_curves_hold_one_row_per_run_and_effective_generation(summary):
    curves, finals, _ = summary
    assert list(curves.columns) == [*aggregate.KEYS, *aggregate.CURVE_COLUMNS]
    coev_ablated = (curves["strategy"] == "coev") & (curves["ablate"] != "none")
    # 600 evaluations are 12 effective generations; coev with a leg disabled does 2 x 250
    assert coev_ablated.sum() == 6 * len(SEEDS) * 10
    assert len(curves) == (63 - 6 * len(SEEDS)) * 12 + 6 * len(SEEDS) * 10
    assert curves.groupby(aggregate.KEYS).size().isin([10, 12]).all()
    one = curves[(curves["strategy"] == "coev") & (curves["ablate"] == "3") & (curves["seed"] == 1)]
    assert one["evaluations"].tolist() == list(range(50, 501, 50))
    assert len(finals) == 63


def test_common_evaluation_count_is_the_smallest_count_every_run_reached(summary, sweep):
    _, finals, meta = summary
    assert meta["common_evaluations"] == 500
    assert meta["common_generations"] == 10
    coev = finals[(finals["strategy"] == "coev") & (finals["ablate"] != "none")]
    assert (coev["evaluations"] == 500).all()
    assert (finals.loc[finals["strategy"] != "coev", "evaluations"] == 600).all()
    for row in finals.itertuples():
        logged = pd.read_parquet(Path(row.run) / layout.EVALUATIONS)
        assert row.best_fitness_common == logged.loc[logged["evaluation"] < 500, "fitness"].max()
        assert row.best_fitness == logged["fitness"].max()


def test_finals_name_each_run_folder_and_meta_lists_every_run(summary, sweep):
    _, finals, meta = summary
    assert sorted(finals["run"]) == sorted(map(str, sweep))
    assert meta["seeds"] == list(SEEDS)
    assert meta["strategies"] == list(SWEEP_STRATEGIES)
    assert meta["conditions"] == list(choices.conditions(6))
    assert (meta["budget"], meta["window"], meta["scale"]) == (BUDGET, WINDOW, SCALE)
    assert (meta["engine"], meta["fitness"]) == (ENGINE, FITNESS)
    assert len(meta["runs"]) == 63
    assert {r["engine"] for r in meta["runs"]} == {ENGINE}
    assert {r["fitness"] for r in meta["runs"]} == {FITNESS}
    assert set(finals["fitness"]) == {FITNESS}
    assert {r["status"] for r in meta["runs"]} == {"complete"}
    assert all(r["git_commit"] == "0" * 40 for r in meta["runs"])


def test_aggregation_reads_each_log_once_and_only_the_columns_it_needs(sweep, monkeypatch):
    reads: list[tuple[str, tuple[str, ...]]] = []
    real_read = pd.read_parquet

    def recording_read(path, columns=None, **kw):
        reads.append((Path(path).name, tuple(columns or ())))
        return real_read(path, columns=columns, **kw)

    monkeypatch.setattr(aggregate.pd, "read_parquet", recording_read)
    aggregate.aggregate(sweep, SCALE)
    evaluations = [cols for name, cols in reads if name == layout.EVALUATIONS]
    generations = [cols for name, cols in reads if name == layout.GENERATIONS]
    assert len(evaluations) == len(generations) == len(sweep)
    assert set(evaluations) == {("evaluation", "fitness")}
    assert set(generations) == {tuple(aggregate.CURVE_COLUMNS)}


def test_aggregation_refuses_a_run_that_is_not_complete(tmp_path):
    runs = [
        fabricate.fabricate_run(tmp_path / f"s{seed}", "coev", "none", seed, budget=600)
        for seed in range(2)
    ]
    manifest = atomic.read_json(runs[1] / layout.MANIFEST)
    atomic.atomic_write_json(runs[1] / layout.MANIFEST, dict(manifest, status="running"))
    with pytest.raises(
        aggregate.AggregationError, match=r"not complete(.|\n)*s1 \(status 'running'"
    ):
        aggregate.aggregate(runs, "smoke")


@pytest.mark.parametrize(("field", "value"), [("budget", 900), ("window", 2.0)])
def test_aggregation_refuses_runs_that_disagree_on_budget_or_window(tmp_path, field, value):
    runs = [
        fabricate.fabricate_run(tmp_path / "a", "decentralized", "none", 0, budget=600, window=1.0)
    ]
    other = {"budget": 600, "window": 1.0, field: value}
    runs.append(fabricate.fabricate_run(tmp_path / "b", "decentralized", "none", 1, **other))
    with pytest.raises(aggregate.AggregationError, match=f"disagree on {field}"):
        aggregate.aggregate(runs, "smoke")


def test_aggregation_refuses_runs_of_another_scale(tmp_path):
    runs = [fabricate.fabricate_run(tmp_path / "a", "coev", "2", 0, scale="smoke", budget=600)]
    with pytest.raises(aggregate.AggregationError, match="not 'paper'"):
        aggregate.aggregate(runs, "paper")


def test_aggregation_refuses_runs_of_another_engine_or_of_two(tmp_path):
    pybullet = fabricate.fabricate_run(tmp_path / "a", "coev", "2", 0, budget=600)
    mujoco = fabricate.fabricate_run(tmp_path / "b", "coev", "2", 1, budget=600, engine="mujoco")
    with pytest.raises(aggregate.AggregationError, match="of engine 'pybullet', not 'mujoco'"):
        aggregate.aggregate([pybullet], "smoke", "mujoco")
    with pytest.raises(aggregate.AggregationError, match="disagree on engine"):
        aggregate.aggregate([pybullet, mujoco], "smoke", "mujoco")
    summary = aggregate.aggregate([mujoco], "smoke", "mujoco")
    assert set(summary.finals["engine"]) == set(summary.curves["engine"]) == {"mujoco"}
    assert summary.meta["engine"] == "mujoco"
    # a MuJoCo run's physics step is MuJoCo's own, not PyBullet's sim.physics_step
    manifest = atomic.read_json(mujoco / layout.MANIFEST)
    assert summary.meta["physics_step"] == manifest["config"]["sim"]["mujoco"]["timestep"]
    assert summary.meta["physics_step"] != manifest["config"]["sim"]["physics_step"]


def test_aggregation_refuses_runs_of_another_fitness_or_of_two(tmp_path):
    paper = fabricate.fabricate_run(tmp_path / "a", "coev", "2", 0, budget=600)
    walking = fabricate.fabricate_run(tmp_path / "b", "coev", "2", 1, budget=600, fitness="walking")
    with pytest.raises(aggregate.AggregationError, match="of fitness 'paper', not 'walking'"):
        aggregate.aggregate([paper], "smoke", "pybullet", "walking")
    with pytest.raises(aggregate.AggregationError, match="disagree on fitness"):
        aggregate.aggregate([paper, walking], "smoke", "pybullet", "walking")
    summary = aggregate.aggregate([walking], "smoke", "pybullet", "walking")
    assert set(summary.finals["fitness"]) == set(summary.curves["fitness"]) == {"walking"}
    assert summary.meta["fitness"] == "walking"
    assert list(summary.finals.columns[:5]) == ["engine", "fitness", "strategy", "ablate", "seed"]


def test_a_manifest_from_before_the_fitness_group_is_the_papers_fitness(tmp_path):
    run = fabricate.fabricate_run(tmp_path / "old", "coev", "none", 0, budget=600)
    manifest = atomic.read_json(run / layout.MANIFEST)
    del manifest["config"]["fitness"]
    atomic.atomic_write_json(run / layout.MANIFEST, manifest)
    summary = aggregate.aggregate([run], "smoke", "pybullet", "paper")
    assert summary.meta["fitness"] == "paper"
    assert summary.finals["fitness"].tolist() == ["paper"]


def test_a_manifest_from_before_runs_named_their_engine_is_pybullets(tmp_path):
    run = fabricate.fabricate_run(tmp_path / "old", "coev", "none", 0, budget=600)
    manifest = atomic.read_json(run / layout.MANIFEST)
    del manifest["config"]["sim"]["engine"]
    atomic.atomic_write_json(run / layout.MANIFEST, manifest)
    summary = aggregate.aggregate([run], "smoke", "pybullet")
    assert summary.meta["engine"] == "pybullet"
    assert summary.finals["engine"].tolist() == ["pybullet"]


def test_aggregation_command_line_exits_with_the_reason(tmp_path, capsys):
    run = fabricate.fabricate_run(tmp_path / "a", "coev", "none", 0, budget=600, status="failed")
    with pytest.raises(SystemExit) as stop:
        aggregate.main(
            [
                "--engine",
                "pybullet",
                "--fitness",
                "paper",
                "--scale",
                "smoke",
                "--curves",
                str(tmp_path / "c.parquet"),
                "--finals",
                str(tmp_path / "f.parquet"),
                "--meta",
                str(tmp_path / "m.json"),
                str(run),
            ]
        )
    assert stop.value.code == 1
    assert "status 'failed'" in capsys.readouterr().err
    assert not (tmp_path / "m.json").exists()


def test_summary_files_are_written_without_leftover_temporary_files(summary_files):
    folder = summary_files["meta"].parent
    assert sorted(p.name for p in folder.iterdir()) == [
        "curves.parquet",
        "finals.parquet",
        "meta.json",
    ]


# -- statistics -----------------------------------------------------------------------------
def test_confidence_interval_matches_the_t_formula_by_hand():
    band = stats.mean_confidence_interval(np.array([[1.0, 10.0], [2.0, np.nan], [3.0, 30.0]]))
    # column 0: mean 2, s = 1, n = 3, t(0.975, 2) = 4.302652729911275
    half = 4.302652729911275 / np.sqrt(3)
    assert band.mean[0] == pytest.approx(2.0)
    assert (band.low[0], band.high[0]) == pytest.approx((2.0 - half, 2.0 + half))
    # column 1: 10 and 30: mean 20, s = sqrt(200), n = 2, t(0.975, 1) = 12.706204736174707
    half = 12.706204736174707 * np.sqrt(200) / np.sqrt(2)
    assert band.mean[1] == pytest.approx(20.0)
    assert band.high[1] == pytest.approx(20.0 + half)
    assert band.n.tolist() == [3, 2]


def test_confidence_interval_of_one_seed_has_no_band():
    band = stats.mean_confidence_interval(np.array([[4.0, 5.0]]))
    assert band.mean.tolist() == [4.0, 5.0]
    assert np.isnan(band.low).all() and np.isnan(band.high).all()


def test_holm_adjusts_a_known_family():
    # sorted 0.005, 0.01, 0.03, 0.04 with m = 4: 4*0.005 = 0.02, 3*0.01 = 0.03,
    # 2*0.03 = 0.06, 1*0.04 = 0.04 -> monotone 0.06
    adjusted = stats.holm(np.array([0.01, 0.04, 0.03, 0.005]))
    assert adjusted == pytest.approx([0.03, 0.06, 0.06, 0.02])


def test_holm_caps_at_one_and_skips_missing_tests():
    adjusted = stats.holm(np.array([0.5, np.nan, 0.4]))
    # m = 2: 2*0.4 = 0.8, then max(0.8, 1*0.5) = 0.8
    assert adjusted[[0, 2]] == pytest.approx([0.8, 0.8])
    assert np.isnan(adjusted[1])
    assert stats.holm(np.array([0.6, 0.7])) == pytest.approx([1.0, 1.0])


def test_vargha_delaney_a12_of_known_samples():
    # a=[1,2,3] vs b=[1,1,1]: 3 ties (1.5) + 6 wins, over 9 pairs
    assert stats.vargha_delaney_a12(np.array([1, 2, 3]), np.array([1, 1, 1])) == pytest.approx(
        7.5 / 9
    )
    assert stats.vargha_delaney_a12(np.array([5, 6]), np.array([1, 2])) == 1.0
    assert stats.vargha_delaney_a12(np.array([1, 2]), np.array([5, 6])) == 0.0
    assert stats.vargha_delaney_a12(np.array([1, 2]), np.array([1, 2])) == 0.5


def test_mann_whitney_u_of_separated_samples_gives_the_exact_p():
    # 3 vs 3, all of a below b: U = 0; exact two-sided p = 2 / C(6, 3) = 0.1
    u, p = stats.mann_whitney_u(np.array([1.0, 2.0, 3.0]), np.array([4.0, 5.0, 6.0]))
    assert u == 0.0
    assert p == pytest.approx(0.1)


def test_mann_whitney_u_of_tied_or_empty_samples():
    assert stats.mann_whitney_u(np.array([2.0, 2.0]), np.array([2.0]))[1] == 1.0
    assert np.isnan(stats.mann_whitney_u(np.array([]), np.array([1.0]))[1])


def test_generations_to_fraction_finds_the_first_crossing():
    x = np.array([1.0, 2.0, 3.0, 4.0])
    assert stats.generations_to_fraction(x, np.array([1.0, 5.0, 9.0, 10.0])) == 3.0
    assert stats.generations_to_fraction(x, np.array([9.5, 9.6, 9.8, 10.0])) == 1.0
    assert np.isnan(stats.generations_to_fraction(x, np.zeros(4)))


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
    figures.write_figures([(curves, finals, meta)], tmp_path)
    for name in ("max-fitness_ablate-2.pdf", "max-fitness_ablate-2.png"):
        here, there = (folder / ENGINE / FITNESS / name for folder in (tmp_path, figure_dir))
        assert here.read_bytes() == there.read_bytes()


def test_condition_figure_names_the_leg_and_states_its_provenance(summary):
    curves, _, meta = summary
    fig = figures.condition_figure(curves, "2", "fitness_max", meta)
    ax = fig.axes[0]
    assert ax.get_title() == (
        "Maximum fitness over time in PyBullet, paper fitness "
        f"({robot.mantis().leg_label(2)} disabled)"
    )
    footer = " ".join(t.get_text() for t in fig.texts)
    assert "engine pybullet, fitness paper, scale demo" in footer and "3 seeds" in footer
    assert "budget 600 evaluations" in footer and "window 5 s" in footer
    figures.plt.close(fig)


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


@pytest.mark.parametrize("width", [4.0, 6.0, 9.6])
def test_a_footer_is_broken_between_fields_into_lines_the_figure_holds(width):
    fig = figures.plt.figure(figsize=(width, 4), layout="constrained")
    figures._footer(fig, *LEG_METAS)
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
    figures.plt.close(fig)


def test_each_strategy_keeps_its_colour_in_every_figure(summary):
    curves, _, meta = summary
    for ablate, column in (("none", "fitness_mean"), ("4", "fitness_max")):
        fig = figures.condition_figure(curves, ablate, column, meta)
        colours = {
            line.get_label().split(" (n=")[0]: line.get_color() for line in fig.axes[0].lines
        }
        assert colours == {s: labels.STRATEGY_COLOURS[s] for s in SWEEP_STRATEGIES}
        assert len(set(colours.values())) == len(colours)  # and no two strategies share one
        figures.plt.close(fig)


def test_curves_are_the_mean_over_seeds_against_effective_generations(summary):
    curves, _, meta = summary
    fig = figures.condition_figure(curves, "none", "fitness_max", meta)
    line = next(ln for ln in fig.axes[0].lines if ln.get_label().startswith("coev"))
    rows = curves[(curves["strategy"] == "coev") & (curves["ablate"] == "none")]
    expected = rows.groupby("evaluations")["fitness_max"].mean()
    np.testing.assert_allclose(line.get_xdata(), expected.index / 50)
    np.testing.assert_allclose(line.get_ydata(), expected.to_numpy())
    figures.plt.close(fig)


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


# -- two engines, side by side ----------------------------------------------------------------
ENGINES = ("pybullet", "mujoco")
FEW_CONDITIONS = ("none", "2")


@pytest.fixture(scope="module")
def engine_summaries(sweep, tmp_path_factory) -> dict[str, dict[str, Path]]:
    """The summaries of the same sweep under both engines (the 63 PyBullet runs above and 63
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
    figures.main(summary_args(out, summaries["mujoco"], summaries["pybullet"]))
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
    fig = figures.comparison_final_best_figure(summaries)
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
    figures.plt.close(fig)


def test_comparison_of_max_fitness_has_one_row_per_engine_and_column_per_condition(
    engine_summaries,
):
    summaries = [read_summary(engine_summaries[engine]) for engine in ENGINES]
    fig = figures.comparison_max_fitness_figure(summaries)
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
    figures.plt.close(fig)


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
    for words in (
        "under PyBullet and MuJoCo",
        "Engine pybullet, fitness paper, scale demo",
        "Engine mujoco, fitness paper, scale demo",
        "conditions of each engine",
    ):
        assert words in caption, words
    out = compile_latex(engines_tex, tmp_path)
    assert out.returncode == 0, out.stdout[-3000:]
    assert "Overfull \\hbox" not in out.stdout


@pytest.mark.parametrize("module", [figures, table])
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


# -- two fitnesses, side by side --------------------------------------------------------------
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
    figures.main(summary_args(out, summaries["walking"], summaries["paper"]))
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
    fig = figures.comparison_final_best_figure(read)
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
    figures.plt.close(fig)
    fig = figures.comparison_max_fitness_figure(read)
    rows = np.array(fig.axes).reshape(len(FITNESSES), len(FEW_CONDITIONS))
    assert [row[0].get_ylabel().split("\n")[0] for row in rows] == [
        "paper fitness",
        "walking fitness",
    ]
    figures.plt.close(fig)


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
    assert "Engine pybullet, fitness walking, scale demo" in caption
