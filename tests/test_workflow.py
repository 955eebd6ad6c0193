"""The Snakemake workflow: lint, the jobs it plans, its profiles, its sweep's schema.

The whole pipeline, with the real engine, is run by tests/test_pipeline.py."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from hexapod_ga import robot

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
        "replay": 210,
        "aggregate": 1,
        "gaits_summary": 1,
        "table": 1,
        "gaits_table": 1,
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
