"""The whole pipeline with the real physics at smoke scale, on the smallest sweep that still makes
every kind of output (tests/support/workflow.py's SMALL_SWEEP: 3 strategies x 2 seeds, leg 2
disabled):
under both fitnesses, every figure (each fitness's and their comparison), the tables with a
block per fitness, every recording; a pipeline interrupted like a user's Ctrl-C, started again
with the same command (test_interrupted_pipeline.py); and the smoke pipeline under MuJoCo
(``engine=mujoco``), all legs working.

The full 7-condition plan is checked by dry runs (tests/workflow/test_workflow.py) and the figures
and tables of 7 conditions on made-up runs (tests/report/test_figures.py, test_results_table.py).

Slow: the two-fitness pipeline is 12 runs of ``python -m hexapod_ga``, 12 replays and 12
robustness tests on 2 cores; the interrupted one runs 6 of its runs again, and the MuJoCo one 6
in the other engine.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pandas as pd
import pytest
from PIL import Image
from support.pipeline import TIMEOUT, run_folders, summary_dir
from support.report import (
    CELL,
    FITNESS_COMPARISON_STEMS,
    compile_latex,
    expected_figure_stems,
    pdf_pages,
    table_blocks,
    table_rows,
)
from support.workflow import SMOKE_PIPELINE, SNAKEMAKE, SWEEP_STRATEGIES, snakemake

from hexapod_ga.report import command_line, findings, labels
from hexapod_ga.runfolder import atomic, layout

pytestmark = [pytest.mark.slow, pytest.mark.pipeline]
CONDITIONS = ("2",)  # SMALL_SWEEP's
FITNESSES = ("paper", "walking")  # SMOKE_PIPELINE's
RUNS = len(SWEEP_STRATEGIES) * len(CONDITIONS) * 2  # per setting: 2 seeds at smoke scale
# The engine's path through the pipeline needs one condition, all legs working (the one the
# pipelines above leave out: every leg's locked and limp robustness tests), and the paper's two
# strategies (every strategy's MuJoCo runs are tests/reference's): 4 runs.
MUJOCO_CONDITIONS = ("none",)
MUJOCO_STRATEGIES = ("decentralized", "coev")
MUJOCO_RUNS = len(MUJOCO_STRATEGIES) * len(MUJOCO_CONDITIONS) * 2
MUJOCO_COMMAND = (
    "--cores",
    "2",
    "--config",
    "scale=smoke",
    "conditions=[none]",
    f"strategies=[{','.join(MUJOCO_STRATEGIES)}]",
    "engine=mujoco",
    "--",
    "reports/figures",
)
RERUN = Path(SNAKEMAKE).with_name("rerun")


# smoke_pipeline: the local smoke pipeline made with SMOKE_PIPELINE (both fitnesses), shared
# with tests/workflow/test_slurm.py (tests/conftest.py).


def check_figure(figures: Path, stem: str) -> None:
    pdf = figures / f"{stem}.pdf"
    assert pdf.read_bytes().startswith(b"%PDF"), stem
    assert pdf_pages(pdf) >= 1, stem
    with Image.open(figures / f"{stem}.png") as png:
        png.verify()


def check_figures_and_table(
    workdir: Path,
    engine: str,
    fitnesses: tuple[str, ...],
    tmp_path: Path,
    conditions: tuple[str, ...] = CONDITIONS,
    strategies: tuple[str, ...] = SWEEP_STRATEGIES,
) -> None:
    """The figures of one engine's smoke pipeline under its fitnesses (with two, also their
    comparison), and a table of its summaries that compiles: a block per fitness with two."""
    figures = workdir / "reports" / "figures"
    # one engine: its own folder (a folder per fitness in it) and the footfall diagrams; with two
    # fitnesses their comparison (Snakemake's .snakemake_timestamp of the directory output aside)
    compared = FITNESS_COMPARISON_STEMS if len(fitnesses) > 1 else []
    shown = sorted(p.name for p in figures.iterdir() if not p.name.startswith("."))
    assert shown == sorted(
        [engine, "gaits", *(f"{stem}.{fmt}" for stem in compared for fmt in ("pdf", "png"))]
    )
    assert sorted(p.name for p in (figures / engine).iterdir()) == sorted(fitnesses)
    for fitness in fitnesses:
        for stem in expected_figure_stems(engine, conditions, fitness):
            check_figure(figures, stem)
    for stem in compared:
        check_figure(figures, stem)

    tex = workdir / "reports" / "results.tex"
    compiled = compile_latex(tex, tmp_path)
    assert compiled.returncode == 0, compiled.stdout[-3000:]
    text = tex.read_text()
    if len(fitnesses) > 1:
        blocks = table_blocks(text)
        assert list(blocks) == [labels.fitness_label(f) for f in fitnesses]
    else:
        blocks = {labels.fitness_label(fitnesses[0]): table_rows(text)}
    if len(fitnesses) > 1:  # what the settings share, once; each block names its fitness
        assert f"Engine {engine}, scale smoke" in text and text.count("scale smoke") == 1
    else:
        assert f"Engine {engine}, fitness {fitnesses[0]}, scale smoke" in text
    for fitness in fitnesses:
        finals = pd.read_parquet(summary_dir(workdir, engine, fitness) / "finals.parquet")
        runs = len(strategies) * len(conditions) * 2
        assert len(finals) == runs and set(finals["engine"]) == {engine}
        assert set(finals["fitness"]) == {fitness}
        rows = blocks[labels.fitness_label(fitness)]
        assert list(rows) == [labels.condition_label(a) for a in conditions]
        grouped = finals.groupby(["ablate", "strategy"])["best_fitness_common"]
        for ablate in conditions:
            cells = rows[labels.condition_label(ablate)]
            for i, strategy in enumerate(strategies):
                match = CELL.fullmatch(cells[2 * i])
                values = grouped.get_group((ablate, strategy))
                assert match and match["mean"] == f"{values.mean():.2f}", (fitness, cells[2 * i])
                assert match["sd"] == f"{values.std(ddof=1):.2f}", (fitness, cells[2 * i])


def test_smoke_pipeline_makes_every_figure_and_a_table_of_the_summary(smoke_pipeline, tmp_path):
    check_figures_and_table(smoke_pipeline, "pybullet", FITNESSES, tmp_path)

    again = snakemake("-n", *SMOKE_PIPELINE, cwd=smoke_pipeline)
    assert "Nothing to be done" in again.stdout + again.stderr
    config = SMOKE_PIPELINE[SMOKE_PIPELINE.index("--config") : SMOKE_PIPELINE.index("--")]
    report = snakemake("--report", "report.html", *config, cwd=smoke_pipeline)
    assert report.returncode == 0, report.stderr[-3000:]
    html = (smoke_pipeline / "report.html").read_text()
    assert "summary-grid.png" in html and "results.tex" in html
    assert "fitnesses-final-best.png" in html and "findings.md" in html


def test_smoke_pipeline_reports_its_findings_from_the_summaries(smoke_pipeline):
    """reports/findings.md: a section per fitness, recomputed here from the summaries."""
    found = (smoke_pipeline / "reports" / "findings.md").read_text()
    parts = []
    for fitness in FITNESSES:
        curves, finals, meta = command_line.read_summaries(
            *(
                [summary_dir(smoke_pipeline, "pybullet", fitness) / name]
                for name in ("curves.parquet", "finals.parquet", "meta.json")
            )
        )[0]
        parts.append((findings.ahead(curves, meta), findings.spread(finals, meta), meta))
    assert found == findings.to_markdown(parts)
    assert [line[3:] for line in found.splitlines() if line.startswith("## ")] == [
        labels.setting_label(meta) for _, _, meta in parts
    ]


def test_smoke_pipeline_tests_every_best_gait_after_evolution(smoke_pipeline, tmp_path):
    """Every run's robustness.parquet, each setting's summary and figure, and robustness.tex:
    its cells are the summaries' medians, and it compiles with results.tex and gaits.tex in one
    document."""
    from support.report import compile_together

    from hexapod_ga.replay import robustness_tests
    from hexapod_ga.report.tables import robustness_summary as robustness_report
    from hexapod_ga.runfolder import atomic, layout

    for run in run_folders(smoke_pipeline):
        tests = pd.read_parquet(run / layout.ROBUSTNESS)
        disabled = atomic.read_json(run / layout.MANIFEST)["config"]["ablate"] != "none"
        # its own settings, 1 ms, the other engine, each working leg locked and limp, 2 frictions
        assert len(tests) == (15 if disabled else 17), run
        assert set(tests["family"]) == {robustness_tests.OWN, *robustness_tests.FAMILIES}
        own = tests[tests["family"] == robustness_tests.OWN]
        assert own["fitness"].tolist() == own["own_fitness"].tolist(), run  # reproduced
        assert (tests["fitness_name"] == run.parts[-5]).all(), run  # the run's own fitness
    tex = smoke_pipeline / "reports" / "robustness.tex"
    text = tex.read_text()
    family_rows = [
        line for line in text.splitlines() if line.split(" & ")[0] in robustness_tests.FAMILIES
    ]
    for i, fitness in enumerate(FITNESSES):
        summary = summary_dir(smoke_pipeline, "pybullet", fitness)
        rows = pd.read_parquet(summary / "robustness.parquet")
        meta = atomic.read_json(summary / "robustness.json")
        assert meta["fitness"] == fitness and meta["runs_tested"] == RUNS
        numbers = robustness_report.results(rows, meta).set_index("family")
        n = len(robustness_tests.FAMILIES)
        block = family_rows[i * n : (i + 1) * n]  # the fitnesses' blocks, in FITNESSES' order
        for family, line in zip(robustness_tests.FAMILIES, block, strict=True):
            cells = line.removesuffix(r" \\").split(" & ")
            assert cells[0] == family
            for j, strategy in enumerate(SWEEP_STRATEGIES):
                assert f"{numbers.loc[family, f'{strategy}_median']:.2f}" in cells[1 + j]
        check_figure(smoke_pipeline / "reports" / "figures", f"pybullet/{fitness}/robustness")
    reports = smoke_pipeline / "reports"
    together = {name: reports / name for name in ("results.tex", "gaits.tex", "robustness.tex")}
    compiled = compile_together(together, tmp_path)
    assert compiled.returncode == 0, compiled.stdout[-3000:]
    assert "multiply defined" not in compiled.stdout


def test_smoke_pipeline_replays_every_run_into_a_verified_recording(smoke_pipeline, tmp_path):
    runs = run_folders(smoke_pipeline)
    assert len(runs) == len(FITNESSES) * RUNS
    recordings = [run / layout.RECORDING for run in runs]
    verified = subprocess.run(
        [str(RERUN), "rrd", "verify", *map(str, recordings)], capture_output=True, text=True
    )
    assert verified.returncode == 0, verified.stderr[-3000:]
    assert f"{len(recordings)} files verified without error" in verified.stdout + verified.stderr
    for run in runs:
        gait = json.loads((run / layout.GAIT_JSON).read_text())
        best = json.loads((run / layout.BEST).read_text())
        assert gait["fitness"] == best["fitness"], run
    footfalls = smoke_pipeline / "reports" / "figures" / "gaits"
    for fitness in FITNESSES:  # named by engine and fitness
        assert len(sorted(footfalls.glob(f"footfall_pybullet_{fitness}_smoke_*.png"))) == RUNS
    assert len(list(footfalls.glob("*.png"))) == len(FITNESSES) * RUNS
    gaits_tex = smoke_pipeline / "reports" / "gaits.tex"
    assert compile_latex(gaits_tex, tmp_path).returncode == 0
    blocks = table_blocks(gaits_tex.read_text())
    assert list(blocks) == [labels.fitness_label(f) for f in FITNESSES]
    for fitness in FITNESSES:
        gaits = pd.read_parquet(summary_dir(smoke_pipeline, "pybullet", fitness) / "gaits.parquet")
        assert set(gaits["strategy"]) == set(SWEEP_STRATEGIES)
        assert set(gaits["engine"]) == {"pybullet"} and set(gaits["fitness_name"]) == {fitness}
        # each block's tripod index cells are its own fitness's numbers
        rows = blocks[labels.fitness_label(fitness)]
        for number in gaits.itertuples():
            i = SWEEP_STRATEGIES.index(number.strategy) * 3
            cell = rows[labels.condition_label(number.ablate)][i]
            if pd.notna(number.tripod_index_mean):
                assert cell.startswith(f"${number.tripod_index_mean:.2f}"), (fitness, cell)
            else:
                assert cell == "--", (fitness, cell)


# -- the same under MuJoCo ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def mujoco_pipeline(tmp_path_factory):
    """`snakemake --cores 2 --config scale=smoke 'conditions=[none]'
    'strategies=[decentralized,coev]' engine=mujoco -- reports/figures` in an empty folder."""
    workdir = tmp_path_factory.mktemp("smoke-mujoco")
    out = snakemake(*MUJOCO_COMMAND, cwd=workdir, timeout=TIMEOUT)
    assert out.returncode == 0, out.stderr[-5000:]
    return workdir


def test_smoke_pipeline_under_mujoco_makes_its_figures_and_table(mujoco_pipeline, tmp_path):
    check_figures_and_table(
        mujoco_pipeline, "mujoco", ("paper",), tmp_path, MUJOCO_CONDITIONS, MUJOCO_STRATEGIES
    )
    assert not (mujoco_pipeline / "data" / "runs" / "pybullet").exists()
    runs = run_folders(mujoco_pipeline, "mujoco")
    assert len(runs) == MUJOCO_RUNS
    for run in runs:
        manifest = atomic.read_json(run / layout.MANIFEST)
        assert manifest["config"]["sim"]["engine"] == "mujoco", run
        assert "engine=mujoco" in (run / "evolve.log").read_text().splitlines()[0], run
        # replayed in MuJoCo: the logged best fitness again, bit for bit
        gait = json.loads((run / layout.GAIT_JSON).read_text())
        assert gait["run"]["engine"] == "mujoco" and gait["fitness_matches"] is True, run
        # all legs working: its own settings, 1 ms, the other engine, 2 frictions, and each of
        # the six legs locked and limp
        assert len(pd.read_parquet(run / layout.ROBUSTNESS)) == 17, run
    gaits = mujoco_pipeline / "reports" / "figures" / "gaits"
    assert len(sorted(gaits.glob("footfall_mujoco_paper_smoke_*.png"))) == MUJOCO_RUNS
    gaits_tex = mujoco_pipeline / "reports" / "gaits.tex"
    assert "Engine mujoco, fitness paper" in gaits_tex.read_text()
    assert compile_latex(gaits_tex, tmp_path).returncode == 0
