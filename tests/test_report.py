"""The report on synthetic run folders: aggregation, statistics, figures and the results table."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from PIL import Image
from scipy import stats as scipy_stats

from hexapod_ga import records, robot
from hexapod_ga.report import aggregate, figures, labels, stats, table, testing

SEEDS = (0, 1, 2)
BUDGET = 600  # decentralized, centralized and coev end at 600; coev with a leg disabled at 500
WINDOW = 5.0
SCALE = "demo"
LATEX_PACKAGES = "texlive-latex-base texlive-latex-recommended"


def run_dir(root: Path, strategy: str, ablate: str, seed: int) -> Path:
    return root / "runs" / SCALE / strategy / f"ablate-{ablate}" / f"seed-{seed}"


def fabricate_sweep(root: Path) -> list[Path]:
    return [
        testing.fabricate_run(
            run_dir(root, strategy, ablate, seed),
            strategy,
            ablate,
            seed,
            scale=SCALE,
            budget=BUDGET,
            window=WINDOW,
        )
        for strategy in labels.STRATEGIES
        for ablate in labels.CONDITIONS
        for seed in SEEDS
    ]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> list[Path]:
    """63 complete synthetic runs: 3 strategies x 7 conditions x 3 seeds."""
    return fabricate_sweep(tmp_path_factory.mktemp("sweep"))


@pytest.fixture(scope="module")
def summary_files(sweep, tmp_path_factory) -> dict[str, Path]:
    """The summary written by the aggregation's command line."""
    out = tmp_path_factory.mktemp("summary")
    paths = {
        name: out / f"{name}.{ext}"
        for name, ext in (("curves", "parquet"), ("finals", "parquet"), ("meta", "json"))
    }
    aggregate.main(
        [
            "--scale",
            SCALE,
            "--curves",
            str(paths["curves"]),
            "--finals",
            str(paths["finals"]),
            "--meta",
            str(paths["meta"]),
            *map(str, sweep),
        ]
    )
    return paths


@pytest.fixture(scope="module")
def summary(summary_files):
    return (
        pd.read_parquet(summary_files["curves"]),
        pd.read_parquet(summary_files["finals"]),
        json.loads(summary_files["meta"].read_text()),
    )


def summary_args(summary_files, out: Path) -> list[str]:
    """The command line the report steps share: the three summary files and an output."""
    return [
        *("--curves", str(summary_files["curves"])),
        *("--finals", str(summary_files["finals"])),
        *("--meta", str(summary_files["meta"])),
        *("--out", str(out)),
    ]


@pytest.fixture(scope="module")
def figure_dir(summary_files, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("figures") / "figures"
    figures.main(summary_args(summary_files, out))
    return out


@pytest.fixture(scope="module")
def results_tex(summary_files, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("table") / "results.tex"
    table.main(summary_args(summary_files, out))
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
        logged = pd.read_parquet(Path(row.run) / records.EVALUATIONS)
        assert row.best_fitness_common == logged.loc[logged["evaluation"] < 500, "fitness"].max()
        assert row.best_fitness == logged["fitness"].max()


def test_finals_name_each_run_folder_and_meta_lists_every_run(summary, sweep):
    _, finals, meta = summary
    assert sorted(finals["run"]) == sorted(map(str, sweep))
    assert meta["seeds"] == list(SEEDS)
    assert meta["strategies"] == list(labels.STRATEGIES)
    assert meta["conditions"] == list(labels.CONDITIONS)
    assert (meta["budget"], meta["window"], meta["scale"]) == (BUDGET, WINDOW, SCALE)
    assert len(meta["runs"]) == 63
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
    evaluations = [cols for name, cols in reads if name == records.EVALUATIONS]
    generations = [cols for name, cols in reads if name == records.GENERATIONS]
    assert len(evaluations) == len(generations) == len(sweep)
    assert set(evaluations) == {("evaluation", "fitness")}
    assert set(generations) == {tuple(aggregate.CURVE_COLUMNS)}


def test_aggregation_refuses_a_run_that_is_not_complete(tmp_path):
    runs = [
        testing.fabricate_run(tmp_path / f"s{seed}", "coev", "none", seed, budget=600)
        for seed in range(2)
    ]
    manifest = records.read_json(runs[1] / records.MANIFEST)
    records.atomic_write_json(runs[1] / records.MANIFEST, dict(manifest, status="running"))
    with pytest.raises(
        aggregate.AggregationError, match=r"not complete(.|\n)*s1 \(status 'running'"
    ):
        aggregate.aggregate(runs, "smoke")


@pytest.mark.parametrize(("field", "value"), [("budget", 900), ("window", 2.0)])
def test_aggregation_refuses_runs_that_disagree_on_budget_or_window(tmp_path, field, value):
    runs = [
        testing.fabricate_run(tmp_path / "a", "decentralized", "none", 0, budget=600, window=1.0)
    ]
    other = {"budget": 600, "window": 1.0, field: value}
    runs.append(testing.fabricate_run(tmp_path / "b", "decentralized", "none", 1, **other))
    with pytest.raises(aggregate.AggregationError, match=f"disagree on {field}"):
        aggregate.aggregate(runs, "smoke")


def test_aggregation_refuses_runs_of_another_scale(tmp_path):
    runs = [testing.fabricate_run(tmp_path / "a", "coev", "2", 0, scale="smoke", budget=600)]
    with pytest.raises(aggregate.AggregationError, match="not 'paper'"):
        aggregate.aggregate(runs, "paper")


def test_aggregation_command_line_exits_with_the_reason(tmp_path, capsys):
    run = testing.fabricate_run(tmp_path / "a", "coev", "none", 0, budget=600, status="failed")
    with pytest.raises(SystemExit) as stop:
        aggregate.main(
            [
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


# -- figures ----------------------------------------------------------------------------------
def expected_figure_stems() -> list[str]:
    stems = [
        f"{kind}_ablate-{ablate}"
        for ablate in labels.CONDITIONS
        for kind in ("mean-fitness", "max-fitness")
    ]
    return [*stems, "summary-grid", "final-best"]


def pdf_pages(path: Path) -> int:
    if shutil.which("pdfinfo"):
        info = subprocess.run(["pdfinfo", str(path)], capture_output=True, text=True, check=True)
        return int(re.search(r"^Pages:\s+(\d+)", info.stdout, re.M).group(1))
    return len(re.findall(rb"/Type\s*/Page[^s]", path.read_bytes()))


def test_every_figure_is_written_as_a_pdf_and_a_png(figure_dir):
    stems = expected_figure_stems()
    assert len(stems) == 16  # 7 conditions x (mean, max), the grid, the final best
    assert sorted(p.name for p in figure_dir.iterdir()) == sorted(
        f"{stem}.{fmt}" for stem in stems for fmt in ("pdf", "png")
    )
    for stem in stems:
        pdf = figure_dir / f"{stem}.pdf"
        assert pdf.read_bytes().startswith(b"%PDF")
        assert pdf_pages(pdf) == 1
        with Image.open(figure_dir / f"{stem}.png") as png:
            png.verify()
            assert png.format == "PNG" and png.size[0] > 300


def test_figures_are_reproducible_byte_for_byte(summary, figure_dir, tmp_path):
    curves, finals, meta = summary
    meta = dict(meta, conditions=["2"])
    figures.write_figures(curves, finals, meta, tmp_path)
    for name in ("max-fitness_ablate-2.pdf", "max-fitness_ablate-2.png"):
        assert (tmp_path / name).read_bytes() == (figure_dir / name).read_bytes()


def test_condition_figure_names_the_leg_and_states_its_provenance(summary):
    curves, _, meta = summary
    fig = figures.condition_figure(curves, "2", "fitness_max", meta)
    ax = fig.axes[0]
    assert ax.get_title() == f"Maximum fitness over time ({robot.leg_label(2)} disabled)"
    footer = " ".join(t.get_text() for t in fig.texts)
    assert "scale demo" in footer and "3 seeds" in footer
    assert "budget 600 evaluations" in footer and "window 5 s" in footer
    figures.plt.close(fig)


def test_each_strategy_keeps_its_colour_in_every_figure(summary):
    curves, _, meta = summary
    for ablate, column in (("none", "fitness_mean"), ("4", "fitness_max")):
        fig = figures.condition_figure(curves, ablate, column, meta)
        colours = {
            line.get_label().split(" (n=")[0]: line.get_color() for line in fig.axes[0].lines
        }
        assert colours == labels.STRATEGY_COLOURS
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


# -- the table --------------------------------------------------------------------------------
CELL = re.compile(r"\$(?:\\mathbf\{)?(?P<mean>[\d.]+)\}? \\pm (?:\\mathbf\{)?(?P<sd>[\d.]+)\}?\$")


def table_rows(tex: str) -> dict[str, list[str]]:
    body = tex.split(r"\midrule")[1].split(r"\bottomrule")[0]
    rows = {}
    for line in body.strip().splitlines():
        cells = [c.strip() for c in line.removesuffix(r"\\").split(" & ")]
        rows[cells[0]] = cells[1:]
    return rows


def test_table_cells_equal_mean_and_sd_recomputed_from_finals(results_tex, summary):
    _, finals, meta = summary
    rows = table_rows(results_tex.read_text())
    assert list(rows) == [labels.condition_label(a) for a in labels.CONDITIONS]
    grouped = finals.groupby(["ablate", "strategy"])["best_fitness_common"]
    for ablate in labels.CONDITIONS:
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


def test_table_tests_decentralized_against_coev_with_holm_over_conditions(results_tex, summary):
    _, finals, _ = summary
    raw, a12 = [], []
    for ablate in labels.CONDITIONS:
        dec = finals[(finals["strategy"] == "decentralized") & (finals["ablate"] == ablate)]
        coev = finals[(finals["strategy"] == "coev") & (finals["ablate"] == ablate)]
        x, y = dec["best_fitness_common"].to_numpy(), coev["best_fitness_common"].to_numpy()
        raw.append(scipy_stats.mannwhitneyu(x, y, alternative="two-sided").pvalue)
        a12.append(np.mean([(a > b) + 0.5 * (a == b) for a in x for b in y]))
    order = np.argsort(raw)
    holm = np.empty(len(raw))
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(raw) - rank) * raw[i]))
        holm[i] = running
    rows = table_rows(results_tex.read_text())
    for ablate, p, effect in zip(labels.CONDITIONS, holm, a12, strict=True):
        cells = rows[labels.condition_label(ablate)]
        assert cells[-2] == ("$<0.001$" if p < 0.001 else f"{p:.3f}")
        assert cells[-1] == f"{effect:.2f}"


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
        "Scale demo",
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
    tex = table.to_latex(table.results(curves, finals, meta), meta)
    assert "Mann" not in tex and r"A_{12}" not in tex
    assert r"\begin{tabular}{lrrrr}" in tex


def compile_latex(tex: Path, tmp_path: Path) -> subprocess.CompletedProcess:
    if shutil.which("pdflatex") is None:
        pytest.fail(f"pdflatex is missing; the project needs it: apt-get install {LATEX_PACKAGES}")
    shutil.copy(tex, tmp_path / "results.tex")
    (tmp_path / "doc.tex").write_text(
        "\\documentclass{article}\n\\usepackage{booktabs}\n\\begin{document}\n"
        "\\input{results.tex}\n\\end{document}\n"
    )
    return subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_results_tex_compiles_with_pdflatex_in_a_minimal_document(results_tex, tmp_path):
    out = compile_latex(results_tex, tmp_path)
    assert out.returncode == 0, out.stdout[-3000:]
    assert (tmp_path / "doc.pdf").read_bytes().startswith(b"%PDF")
    assert "Overfull \\hbox" not in out.stdout
