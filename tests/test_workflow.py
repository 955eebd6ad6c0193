"""The Snakemake workflow: lint, the jobs it plans, its profiles, and (with a stand-in engine that
simulates nothing) the whole pipeline, interrupted and resumed."""

from __future__ import annotations

import base64
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from hexapod_ga import records, robot
from hexapod_ga.report import labels

REPO = robot.REPO_ROOT
SNAKEFILE = REPO / "Snakefile"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
DEFAULT_PROFILE = REPO / "workflow" / "profiles" / "default"
SLURM_PROFILE = REPO / "workflow" / "profiles" / "slurm"


def snakemake(*args: str, cwd: Path, env: dict | None = None, timeout: float = 600):
    """Run Snakemake on the project's Snakefile in ``cwd``; targets go after ``--``."""
    return subprocess.run(
        [str(SNAKEMAKE), "-s", str(SNAKEFILE), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def planned_jobs(output: str) -> dict[str, int]:
    """The job counts of a dry run's summary table."""
    table = output.split("Job stats:")[1].split("total")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


def test_lint_reports_nothing(tmp_path):
    out = snakemake("--lint", cwd=tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Lints for" not in out.stdout + out.stderr


def test_paper_dry_run_plans_210_evolve_jobs_and_the_report(tmp_path):
    out = snakemake("-n", "-p", "--config", "scale=paper", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert planned_jobs(out.stdout) == {
        "evolve": 210,
        "aggregate": 1,
        "table": 1,
        "figures": 1,
        "all": 1,
    }
    assert "out=data/runs/paper/coev/ablate-3/seed-9 >" in out.stdout
    assert "data/runs/paper/coev/ablate-3/seed-9/checkpoint.pkl" not in out.stdout


def test_default_scale_is_demo_with_two_seeds(tmp_path):
    out = snakemake("-n", "-p", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert planned_jobs(out.stdout)["evolve"] == 3 * 7 * 2
    assert "scale=demo" in out.stdout and "seed-2" not in out.stdout


def test_dry_run_with_the_slurm_profile_uses_its_threads_and_resources(tmp_path):
    # A dry run caps threads at --cores (1 by default); with 8 the profile's threads show.
    out = snakemake(
        "--profile",
        str(SLURM_PROFILE),
        "-n",
        "--cores",
        "8",
        "--config",
        "scale=paper",
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr
    assert f"Using profile {SLURM_PROFILE}" in out.stderr
    assert planned_jobs(out.stdout)["evolve"] == 210
    assert "workers=8 out=data/runs/paper/" in out.stdout
    # 2 x 21 core-hours over 8 threads; memory grows with the workers
    assert "runtime=315" in out.stdout and "mem_mb=5120" in out.stdout


def test_slurm_profile_comments_every_entry():
    lines = SLURM_PROFILE.joinpath("config.yaml").read_text().splitlines()
    for i, line in enumerate(lines):
        if re.match(r"^[a-z-]+:", line):
            assert lines[i - 1].startswith("#") or "#" in line, line


def test_a_wrong_sweep_value_fails_before_anything_runs(tmp_path):
    out = snakemake("-n", "--config", "scale=huge", cwd=tmp_path)
    assert out.returncode != 0
    said = out.stdout + out.stderr
    assert "'huge' is not one of ['smoke', 'demo', 'paper']" in said


# -- the whole workflow with a stand-in engine ---------------------------------------------------
@pytest.fixture(scope="module")
def stand_in_env(tmp_path_factory) -> dict[str, str]:
    """An environment where ``python -m hexapod_ga`` is the stand-in of hexapod_ga.report.testing.

    A package ``hexapod_ga`` earlier on the path whose ``__main__`` is the stand-in, and whose
    other modules are the real package's.
    """
    shim = tmp_path_factory.mktemp("shim") / "hexapod_ga"
    shim.mkdir()
    package = Path(robot.__file__).parent
    (shim / "__init__.py").write_text(f"__path__.append({str(package)!r})\n")
    (shim / "__main__.py").write_text(
        "import sys\nfrom hexapod_ga.report.testing import stand_in_engine\n"
        "sys.exit(stand_in_engine(sys.argv[1:]))\n"
    )
    return dict(os.environ, PYTHONPATH=str(shim.parent))


def run_folders(workdir: Path) -> list[Path]:
    return sorted(p.parent for p in workdir.glob("data/runs/smoke/*/*/*/manifest.json"))


def incomplete_outputs(workdir: Path) -> set[str]:
    """Outputs Snakemake has marked incomplete (their jobs started and did not finish)."""
    marks = workdir / ".snakemake" / "incomplete"
    if not marks.exists():
        return set()
    return {base64.b64decode(p.name).decode() for p in marks.iterdir()}


@pytest.fixture(scope="module")
def stand_in_pipeline(tmp_path_factory, stand_in_env) -> Path:
    """The smoke sweep run through the workflow, uninterrupted, with the stand-in engine."""
    workdir = tmp_path_factory.mktemp("stand-in-pipeline")
    out = snakemake(
        "--cores",
        "2",
        "--config",
        "scale=smoke",
        "--",
        "reports/figures",
        cwd=workdir,
        env=stand_in_env,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return workdir


@pytest.mark.slow
def test_stand_in_pipeline_makes_figures_and_table_then_has_nothing_to_do(
    stand_in_pipeline, stand_in_env
):
    workdir = stand_in_pipeline
    assert (workdir / "reports" / "results.tex").exists()
    pngs = {p.stem for p in (workdir / "reports" / "figures").glob("*.png")}
    assert {f"max-fitness_ablate-{a}" for a in labels.CONDITIONS} <= pngs
    assert len(run_folders(workdir)) == 42
    assert (workdir / "logs" / "aggregate" / "smoke.log").exists()
    again = snakemake(
        "-n", "--config", "scale=smoke", "--", "reports/figures", cwd=workdir, env=stand_in_env
    )
    assert "Nothing to be done" in again.stdout + again.stderr

    report = snakemake(
        "--report", "report.html", "--config", "scale=smoke", cwd=workdir, env=stand_in_env
    )
    assert report.returncode == 0, report.stderr[-3000:]
    html = (workdir / "report.html").read_text()
    assert "summary-grid.png" in html and "results.tex" in html


@pytest.mark.slow
def test_stand_in_pipeline_interrupted_keeps_complete_runs_and_resumes_the_others(
    tmp_path, stand_in_env, stand_in_pipeline
):
    slow = dict(stand_in_env, HEXAPOD_STAND_IN_DELAY="0.05")  # s per effective generation
    command = [
        str(SNAKEMAKE),
        "-s",
        str(SNAKEFILE),
        "--cores",
        "2",
        "--config",
        "scale=smoke",
        "--",
        "reports/figures",
    ]
    with open(tmp_path / "first.log", "w") as log:
        first = subprocess.Popen(
            command,
            cwd=tmp_path,
            env=slow,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        try:
            wait_for_complete_and_half_done_runs(tmp_path, first)
        finally:
            os.killpg(first.pid, signal.SIGKILL)  # the machine went down: no clean-up at all
            first.wait(timeout=60)
    complete, half_done = complete_and_half_done_runs(tmp_path)
    assert complete and half_done
    started = {run: records.read_json(run / records.MANIFEST)["started"] for run in complete}

    # After a kill Snakemake's lock stays: unlock. Without --rerun-incomplete Snakemake refuses
    # the runs it left half-done; the default profile sets it.
    assert snakemake("--unlock", cwd=tmp_path, env=stand_in_env).returncode == 0
    refused = snakemake("-n", "--config", "scale=smoke", cwd=tmp_path, env=stand_in_env)
    assert "IncompleteFilesException" in refused.stdout + refused.stderr
    again = snakemake(
        "--workflow-profile",
        str(DEFAULT_PROFILE),
        "--cores",
        "2",
        "--config",
        "scale=smoke",
        "--",
        "reports/figures",
        cwd=tmp_path,
        env=stand_in_env,
    )
    assert again.returncode == 0, again.stderr[-3000:]
    for run, stamp in started.items():
        assert records.read_json(run / records.MANIFEST)["started"] == stamp, f"{run} redone"
    for run in half_done:
        assert not (run / records.CHECKPOINT).exists()
        log = evolve_log(tmp_path, run).read_text()
        assert "resuming from checkpoint" in log, log
    assert_same_results(tmp_path, stand_in_pipeline, "smoke")


def evolve_log(workdir: Path, run: Path) -> Path:
    """The Snakemake log of a run's evolve job."""
    return workdir / "logs" / "evolve" / f"{run.relative_to(workdir / 'data' / 'runs')}.log"


def complete_and_half_done_runs(workdir: Path) -> tuple[list[Path], list[Path]]:
    """Runs complete (and known to Snakemake as such), and runs that hold a checkpoint."""
    unfinished = incomplete_outputs(workdir)
    complete, half_done = [], []
    for run in run_folders(workdir):
        manifest = run.relative_to(workdir) / records.MANIFEST
        try:
            status = records.read_json(run / records.MANIFEST).get("status")
        except (OSError, json.JSONDecodeError):
            continue
        if status == "complete" and str(manifest) not in unfinished:
            complete.append(run)
        elif (run / records.CHECKPOINT).exists():
            half_done.append(run)
    return complete, half_done


def wait_for_complete_and_half_done_runs(
    workdir: Path, process: subprocess.Popen, timeout: float = 900
) -> None:
    """Poll until a run is complete and another holds a checkpoint."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail("the pipeline ended before it could be interrupted mid-run")
        complete, half_done = complete_and_half_done_runs(workdir)
        if complete and half_done:
            return
        time.sleep(0.05)
    pytest.fail("no moment with a complete run and a half-done one")


def assert_same_results(workdir: Path, reference: Path, scale: str) -> None:
    """The same results.tex, byte for byte, and the same finals, as an uninterrupted pipeline."""
    tex = (workdir / "reports" / "results.tex").read_bytes()
    assert tex == (reference / "reports" / "results.tex").read_bytes()
    finals = pd.read_parquet(workdir / "data" / "summary" / scale / "finals.parquet")
    expected = pd.read_parquet(reference / "data" / "summary" / scale / "finals.parquet")
    pd.testing.assert_frame_equal(finals, expected)
