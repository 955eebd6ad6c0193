"""The whole pipeline with the real engine at smoke scale: every figure, the table, and a run that
is killed half-way and resumed to the same results.

Slow: the smoke sweep is 42 runs of ``python -m hexapod_ga`` on 2 cores, and the second test runs
it again with an interruption.
"""

from __future__ import annotations

import os
import signal
import subprocess

import pandas as pd
import pytest
from PIL import Image
from test_report import CELL, compile_latex, expected_figure_stems, pdf_pages, table_rows
from test_workflow import (
    DEFAULT_PROFILE,
    SNAKEFILE,
    SNAKEMAKE,
    assert_same_results,
    complete_and_half_done_runs,
    evolve_log,
    snakemake,
    wait_for_complete_and_half_done_runs,
)

from hexapod_ga import records
from hexapod_ga.report import labels

pytestmark = pytest.mark.slow
COMMAND = ("--cores", "2", "--config", "scale=smoke", "--", "reports/figures")
TIMEOUT = 3600  # s, for one pipeline


@pytest.fixture(scope="module")
def smoke_pipeline(tmp_path_factory):
    """`snakemake --cores 2 reports/figures --config scale=smoke` in an empty folder."""
    workdir = tmp_path_factory.mktemp("smoke")
    out = snakemake(*COMMAND, cwd=workdir, timeout=TIMEOUT)
    assert out.returncode == 0, out.stderr[-5000:]
    return workdir


def test_smoke_pipeline_makes_every_figure_and_a_table_of_the_summary(smoke_pipeline, tmp_path):
    figures = smoke_pipeline / "reports" / "figures"
    for stem in expected_figure_stems():
        pdf = figures / f"{stem}.pdf"
        assert pdf.read_bytes().startswith(b"%PDF"), stem
        assert pdf_pages(pdf) >= 1, stem
        with Image.open(figures / f"{stem}.png") as png:
            png.verify()

    tex = smoke_pipeline / "reports" / "results.tex"
    compiled = compile_latex(tex, tmp_path)
    assert compiled.returncode == 0, compiled.stdout[-3000:]

    finals = pd.read_parquet(smoke_pipeline / "data" / "summary" / "smoke" / "finals.parquet")
    assert len(finals) == 42
    rows = table_rows(tex.read_text())
    grouped = finals.groupby(["ablate", "strategy"])["best_fitness_common"]
    for ablate in labels.CONDITIONS:
        cells = rows[labels.condition_label(ablate)]
        for i, strategy in enumerate(labels.STRATEGIES):
            match = CELL.fullmatch(cells[2 * i])
            values = grouped.get_group((ablate, strategy))
            assert match and match["mean"] == f"{values.mean():.2f}", cells[2 * i]
            assert match["sd"] == f"{values.std(ddof=1):.2f}", cells[2 * i]


def test_killed_pipeline_keeps_complete_runs_resumes_the_rest_and_ends_the_same(
    smoke_pipeline, tmp_path
):
    command = [str(SNAKEMAKE), "-s", str(SNAKEFILE), *COMMAND]
    with open(tmp_path / "first.log", "w") as log:
        first = subprocess.Popen(
            command, cwd=tmp_path, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
        )
        try:
            wait_for_complete_and_half_done_runs(tmp_path, first, timeout=TIMEOUT)
        finally:
            os.killpg(first.pid, signal.SIGKILL)  # Snakemake and every run, with no clean-up
            first.wait(timeout=60)
    complete, half_done = complete_and_half_done_runs(tmp_path)
    assert complete and half_done
    before = {
        run: (
            records.read_json(run / records.MANIFEST)["started"],
            (run / records.EVALUATIONS).stat().st_mtime_ns,
        )
        for run in complete
    }

    assert snakemake("--unlock", cwd=tmp_path).returncode == 0
    again = snakemake(
        "--workflow-profile", str(DEFAULT_PROFILE), *COMMAND, cwd=tmp_path, timeout=TIMEOUT
    )
    assert again.returncode == 0, again.stderr[-5000:]
    for run, (started, mtime) in before.items():
        assert records.read_json(run / records.MANIFEST)["started"] == started, f"{run} redone"
        assert (run / records.EVALUATIONS).stat().st_mtime_ns == mtime, f"{run} rewritten"
    for run in half_done:
        assert not (run / records.CHECKPOINT).exists(), run
        assert records.read_json(run / records.MANIFEST)["status"] == "complete"
        assert "resuming from checkpoint" in evolve_log(tmp_path, run).read_text(), run
    assert_same_results(tmp_path, smoke_pipeline, "smoke")
