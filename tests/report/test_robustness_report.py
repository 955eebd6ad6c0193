"""The robustness report on made-up run folders and made-up tests: the summary, the per-run
family values, the table (and that it compiles beside results.tex and gaits.tex), the figure;
and the workflow's robustness jobs: planned once, and again only when their code changes."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from support import fabricate
from support.gaits import fabricate_gaits
from support.report import (
    DAMAGED_META,
    compile_together,
    edges_drawn_on,
    overlapping_texts,
    pdf_pages,
)
from support.workflow import SNAKEMAKE, SWEEP_STRATEGIES, planned_jobs

from hexapod_ga.config import choices, robot
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings
from hexapod_ga.replay import robustness_tests
from hexapod_ga.report import labels
from hexapod_ga.report.figures import robustness_figure
from hexapod_ga.report.statistics import stats
from hexapod_ga.report.summaries import aggregate, robustness_runs
from hexapod_ga.report.tables import gait_summary as report_gaits
from hexapod_ga.report.tables import robustness_summary as report
from hexapod_ga.report.tables import table
from hexapod_ga.runfolder import atomic, layout

SCALE, ENGINE = "demo", "pybullet"
STRATEGIES = SWEEP_STRATEGIES
CONDITIONS = ("none", "2")
SEEDS = (0, 1, 2)
KEEPS = {"decentralized": 0.9, "coev": 0.7, "centralized": 0.6}  # made-up typical fraction kept


def fabricate_tests(run: Path, engine: str = ENGINE, reproduced: bool = True) -> Path:
    """A made-up ``robustness.parquet`` for a made-up run folder: the run's real list of tests,
    seeded random fitnesses around the strategy's typical fraction kept."""
    manifest = atomic.read_json(run / layout.MANIFEST)["config"]
    best = atomic.read_json(run / layout.BEST)
    strategy, ablate, seed = manifest["strategy"]["name"], manifest["ablate"], manifest["seed"]
    disabled = None if ablate == "none" else int(ablate)
    tests = robustness_tests.robustness_tests(EvaluationSettings(ablate=disabled))
    rng = np.random.default_rng(
        [seed, SWEEP_STRATEGIES.index(strategy), choices.conditions(6).index(ablate)]
    )
    own = float(best["fitness"])
    fitnesses = own * np.clip(rng.normal(KEEPS[strategy], 0.1, len(tests)), 0, None)
    fitnesses[0] = own if reproduced else own * 0.999
    identity = {
        "engine": engine,
        "fitness_name": "paper",
        "scale": manifest["scale"],
        "strategy": strategy,
        "ablate": ablate,
        "seed": int(seed),
    }
    table = robustness_tests.robustness_table(identity, own, tests, fitnesses)
    atomic.atomic_write_table(run / layout.ROBUSTNESS, table)
    return run


def fabricate_sweep(root: Path, engine: str = ENGINE, scale: str = SCALE) -> list[Path]:
    runs = []
    for strategy in STRATEGIES:
        for ablate in CONDITIONS:
            for seed in SEEDS:
                folder = root / engine / scale / strategy / f"ablate-{ablate}" / f"seed-{seed}"
                run = fabricate.fabricate_run(folder, strategy, ablate, seed, scale, engine=engine)
                # one run whose own settings do not reproduce its fitness
                reproduced = (strategy, ablate, seed) != ("coev", "2", 1)
                runs.append(fabricate_tests(run, engine, reproduced))
    return runs


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> list[Path]:
    """18 made-up runs (3 strategies x 2 conditions x 3 seeds), each with its tests."""
    return fabricate_sweep(tmp_path_factory.mktemp("runs"))


@pytest.fixture(scope="module")
def summary_files(sweep, tmp_path_factory) -> tuple[Path, Path]:
    out = tmp_path_factory.mktemp("summary")
    files = (out / "robustness.parquet", out / "robustness.json")
    report.main(
        ["--engine", ENGINE, "--scale", SCALE, "--summary-out", *map(str, files)]
        + [str(run) for run in sweep]
    )
    return files


@pytest.fixture(scope="module")
def summary(summary_files):
    (only,) = robustness_runs.read_summaries([summary_files])
    return only


# -- the summary ------------------------------------------------------------------------------
def test_summary_holds_every_runs_tests_once_with_its_provenance(summary, sweep):
    rows, meta = summary
    assert len(rows) == 9 * 17 + 9 * 15  # all legs working: 17 tests; leg 2 disabled: 15
    expected = pd.concat([pd.read_parquet(run / layout.ROBUSTNESS) for run in sweep])
    pd.testing.assert_frame_equal(
        rows.sort_values(["strategy", "ablate", "seed", "test"]).reset_index(drop=True),
        expected.sort_values(["strategy", "ablate", "seed", "test"]).reset_index(drop=True),
    )
    assert list(rows["strategy"].drop_duplicates()) == list(STRATEGIES)
    assert (meta["engine"], meta["scale"], meta["fitness"]) == (ENGINE, SCALE, "paper")
    assert meta["strategies"] == list(STRATEGIES) and meta["conditions"] == list(CONDITIONS)
    assert meta["seeds"] == list(SEEDS) and len(meta["runs"]) == 18
    assert (meta["runs_tested"], meta["runs_reproduced"]) == (18, 17)


def test_summary_refuses_a_run_that_was_not_tested(tmp_path):
    run = fabricate.fabricate_run(tmp_path / "run", "coev", "none", 0, SCALE)
    with pytest.raises(aggregate.AggregationError, match="python -m hexapod_ga.robustness"):
        robustness_runs.summarise([run], SCALE, ENGINE)


def test_a_runs_family_value_is_the_median_of_its_tests(summary):
    rows, _ = summary
    fractions = robustness_runs.run_fractions(rows)
    assert len(fractions) == 18 * 4 and set(fractions["family"]) == set(robustness_tests.FAMILIES)
    one = rows[(rows["strategy"] == "coev") & (rows["ablate"] == "2") & (rows["seed"] == 0)]
    got = fractions[
        (fractions["strategy"] == "coev") & (fractions["ablate"] == "2") & (fractions["seed"] == 0)
    ].set_index("family")
    legs = one[one["family"] == "leg failed"]["fraction_kept"]
    assert len(legs) == 10 and got.loc["leg failed", "tests"] == 10
    assert got.loc["leg failed", "fraction_kept"] == np.median(legs)
    frictions = one[one["family"] == "friction"]["fraction_kept"]
    assert got.loc["friction", "fraction_kept"] == pytest.approx(frictions.mean())
    step = one[one["test"] == "physics-1ms"]["fraction_kept"].item()
    assert got.loc["finer step", "fraction_kept"] == step


# -- the table --------------------------------------------------------------------------------
def test_table_numbers_are_medians_over_runs_and_the_tests_of_results_tex(summary):
    rows, meta = summary
    numbers = report.results(rows, meta)
    fractions = robustness_runs.run_fractions(rows)
    assert list(numbers["family"]) == list(robustness_tests.FAMILIES)
    for _, row in numbers.iterrows():
        of = fractions[fractions["family"] == row["family"]]
        for strategy in STRATEGIES:
            values = of[of["strategy"] == strategy]["fraction_kept"]
            assert row[f"{strategy}_median"] == np.median(values)
            assert row[f"{strategy}_n"] == len(CONDITIONS) * len(SEEDS)
        a, b = (of[of["strategy"] == s]["fraction_kept"].to_numpy() for s in table.COMPARED)
        assert row["p"] == stats.mann_whitney_u(a, b)[1]
        assert row["a12"] == stats.vargha_delaney_a12(a, b)
    np.testing.assert_array_equal(numbers["p_holm"], stats.holm(numbers["p"].to_numpy()))
    # the made-up decentralized gaits keep more: A12 near 1
    assert (numbers["a12"] > 0.8).all()


@pytest.fixture(scope="module")
def robustness_tex(summary_files, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("table") / "robustness.tex"
    report.main(["--summary-in", *map(str, summary_files), "--table", str(out)])
    return out


def test_table_shows_each_family_with_the_medians_in_its_cells(robustness_tex, summary):
    rows, meta = summary
    numbers = report.results(rows, meta).set_index("family")
    tex = robustness_tex.read_text()
    lines = {line.split(" & ")[0]: line for line in tex.splitlines() if " & " in line}
    for family in robustness_tests.FAMILIES:
        cells = lines[family].removesuffix(r" \\").split(" & ")
        assert len(cells) == 1 + len(STRATEGIES) + 2
        for i, strategy in enumerate(STRATEGIES):
            assert f"{numbers.loc[family, f'{strategy}_median']:.2f}" in cells[1 + i]
        assert cells[-1] == f"{numbers.loc[family, 'a12']:.2f}"
    assert "Holm-corrected across the 4 families" in tex
    assert "17 of 18 runs reproduced" in tex and "Engine pybullet, fitness paper, scale demo" in tex


def test_robustness_tex_compiles_in_one_document_with_results_tex_and_gaits_tex(
    robustness_tex, sweep, tmp_path
):
    summary_dir = tmp_path / "summary"
    summary_dir.mkdir()
    paths = {n: summary_dir / f"{n}.{e}" for n, e in (("c", "parquet"), ("f", "parquet"))}
    meta = summary_dir / "meta.json"
    aggregate.main(
        ["--engine", ENGINE, "--fitness", "paper", "--scale", SCALE, "--curves", str(paths["c"])]
        + ["--finals", str(paths["f"]), "--meta", str(meta), *map(str, sweep)]
    )
    results_tex = tmp_path / "results.tex"
    table.main(
        ["--curves", str(paths["c"]), "--finals", str(paths["f"]), "--meta", str(meta)]
        + ["--out", str(results_tex)]
    )
    frame, _ = report_gaits.read_runs(fabricate_gaits(tmp_path / "gaits"))
    gaits_tex = tmp_path / "gaits.tex"
    report_gaits.write_table(frame, gaits_tex, tmp_path / "gaits.parquet")
    latex = tmp_path / "latex"
    latex.mkdir()
    tex = {"results.tex": results_tex, "gaits.tex": gaits_tex, "robustness.tex": robustness_tex}
    out = compile_together(tex, latex)
    assert out.returncode == 0, out.stdout[-3000:]
    assert "Overfull \\hbox" not in out.stdout
    assert pdf_pages(latex / "doc.pdf") >= 1
    assert "multiply defined" not in out.stdout  # each table its own label


def test_two_engines_get_a_block_each():
    parts = []
    for engine in ("pybullet", "mujoco"):
        meta = {"engine": engine, "strategies": list(STRATEGIES)}
        numbers = pd.DataFrame(
            {"family": list(robustness_tests.FAMILIES), "p_holm": 0.5, "a12": 0.5}
            | {f"{s}_median": 0.8 for s in STRATEGIES}
            | {f"{s}_n": 6 for s in STRATEGIES}
        )
        meta |= {"scale": "demo", "seeds": [0, 1], "budget": 600, "window": 4.16}
        meta |= {"fitness": "paper", "runs_reproduced": 6, "runs_tested": 6}
        parts.append((numbers, meta))
    tex = report.to_latex(parts)
    assert tex.index(r"\textbf{PyBullet}") < tex.index(r"\textbf{MuJoCo}")
    assert tex.count("finer step &") == 2


# -- the figure -------------------------------------------------------------------------------
def test_figure_has_a_panel_per_condition_and_a_dot_per_seed_strategy_and_family(summary):
    rows, meta = summary
    fig = robustness_figure.robustness_figure(rows, meta)
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in panels] == [labels.condition_label(a) for a in CONDITIONS]
    for ax in panels:
        dots = sum(len(c.get_offsets()) for c in ax.collections)
        assert dots == len(STRATEGIES) * len(SEEDS) * len(robustness_tests.FAMILIES)
    ticks = [t.get_text() for t in panels[0].get_xticklabels()]
    assert ticks == [robustness_runs.FAMILY_LABELS[f] for f in robustness_tests.FAMILIES]
    assert "median over the failed legs" in fig.legends[0].get_title().get_text()


@pytest.mark.parametrize("conditions", [["none"], list(CONDITIONS)])
def test_no_title_legend_or_footer_of_the_figure_runs_off_it(summary, conditions):
    rows, meta = summary
    meta = dict(meta, **DAMAGED_META, conditions=conditions)  # the longest titles
    fig = robustness_figure.robustness_figure(rows[rows["ablate"].isin(conditions)], meta)
    assert edges_drawn_on(fig) == []
    assert overlapping_texts(fig) == []
    robustness_figure.plt.close(fig)


def test_figure_is_written_as_pdf_and_png_in_the_engines_folder(summary_files, tmp_path):
    out = tmp_path / "figures"
    report.main(["--summary-in", *map(str, summary_files), "--figures", str(out)])
    folder = out / ENGINE / "paper"
    assert sorted(p.name for p in folder.iterdir()) == ["robustness.pdf", "robustness.png"]
    assert pdf_pages(folder / "robustness.pdf") == 1


# -- the workflow -----------------------------------------------------------------------------
def copy_workflow(root: Path) -> Path:
    """The repository's workflow and the sources it hashes, in a folder of their own (so that a
    test can change a copy of the code)."""
    shutil.copy(robot.REPO_ROOT / "Snakefile", root / "Snakefile")
    for name in ("conf", "workflow", "src", "urdf"):
        shutil.copytree(
            robot.REPO_ROOT / name, root / name, ignore=shutil.ignore_patterns("__pycache__")
        )
    return root / "Snakefile"


def run_snakemake(snakefile: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(SNAKEMAKE), "-s", str(snakefile), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
    )


SMALL = ("scale=smoke", "strategies=[decentralized,coev]", "conditions=[none,2]")


@pytest.mark.slow  # real Snakemake jobs
@pytest.mark.pipeline
def test_workflow_summarises_and_tabulates_the_tests_of_every_run(tmp_path):
    """Made-up runs with made-up tests in their workflow folders: Snakemake summarises them
    and writes the table, without testing the gaits again (their tests are newer)."""
    for strategy in ("decentralized", "coev"):
        for ablate in ("none", "2"):
            for seed in (0, 1):
                folder = tmp_path / f"data/runs/{ENGINE}/paper/smoke/{strategy}/ablate-{ablate}"
                run = fabricate.fabricate_run(folder / f"seed-{seed}", strategy, ablate, seed)
                fabricate_tests(run)
    snakefile = robot.REPO_ROOT / "Snakefile"
    built = run_snakemake(
        snakefile, "--cores", "1", "--config", *SMALL, "--", "reports/robustness.tex", cwd=tmp_path
    )
    assert built.returncode == 0, built.stderr[-3000:]
    said = built.stdout + built.stderr
    assert "rule robustness:" not in said and "rule robustness_summary:" in said
    tex = (tmp_path / "reports" / "robustness.tex").read_text()
    assert "scale smoke" in tex and "runs per strategy: decentralized 4, coev 4" in tex
    assert (tmp_path / f"data/summary/{ENGINE}/paper/smoke/robustness.json").is_file()


@pytest.mark.slow  # real Snakemake jobs
@pytest.mark.sim
def test_a_tested_run_is_tested_again_only_when_the_code_that_decides_it_changes(tmp_path):
    (tmp_path / "repo").mkdir()
    snakefile = copy_workflow(tmp_path / "repo")
    work = tmp_path / "work"
    run = f"data/runs/{ENGINE}/paper/smoke/coev/ablate-2/seed-0"
    fabricate.fabricate_run(work / run, "coev", "2", 0, "smoke")
    target = f"{run}/{layout.ROBUSTNESS}"

    def planned() -> dict[str, int]:
        out = run_snakemake(snakefile, "-n", "--config", *SMALL, "--", target, cwd=work)
        assert out.returncode == 0, out.stderr[-3000:]
        said = out.stdout + out.stderr
        return {} if "Nothing to be done" in said else planned_jobs(out.stdout)

    assert planned() == {"robustness": 1}
    done = run_snakemake(snakefile, "--cores", "1", "--config", *SMALL, "--", target, cwd=work)
    assert done.returncode == 0, done.stderr[-3000:]
    frame = pd.read_parquet(work / target)
    assert len(frame) == 15 and set(frame["ablate"]) == {"2"}
    log = (work / "data/logs/robustness/pybullet/paper/smoke/coev/ablate-2/seed-0.log").read_text()
    assert "[15/15]" in log

    assert planned() == {}  # complete: nothing to do
    # code that does not decide the result: still nothing
    with open(tmp_path / "repo/src/hexapod_ga/report/table.py", "a") as source:
        source.write("# an edit\n")
    assert planned() == {}
    # the controller does: the gait is tested again, and nothing else runs
    with open(tmp_path / "repo/src/hexapod_ga/evaluate/controller.py", "a") as source:
        source.write("# an edit\n")
    assert planned() == {"robustness": 1}
