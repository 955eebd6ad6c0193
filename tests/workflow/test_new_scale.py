"""A new scale is one file: conf/scale/<name>.yaml in a copy of the project, and the workflow
plans it, checks it and runs it (real Snakemake, a smoke-sized run), its jobs asking for the
defaults of hexapod_ga.config.sweep.scale_jobs until workflow/scales/<name>.yaml says more."""

from __future__ import annotations

import json

import pytest
from support.workflow import copy_project, planned_jobs, snakemake

pytestmark = pytest.mark.pipeline

# A smoke-sized scale of its own: 300 evaluations (6 generations of 50) of a 0.32 s window.
TINY = """\
# @package _global_
scale: tiny
budget: ${whole_budget:300,${robot.legs}}
sim:
  window: 0.32
  settle_steps: 2
  physics_step: 0.016
"""
ONE_RUN = ("scale=tiny", "strategies=[decentralized]", "conditions=[none]", "seeds=[0]")
RUN = "data/runs/pybullet/paper/tiny/decentralized/ablate-none/seed-0"


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """A copy of the project with the scale `tiny` added as its one file, and its environment."""
    folder = tmp_path_factory.mktemp("project")
    env = copy_project(folder)
    (folder / "conf" / "scale" / "tiny.yaml").write_text(TINY)
    return folder, env


def run(project, tmp_path, *args):
    folder, env = project
    return snakemake(*args, cwd=tmp_path, env=env, snakefile=folder / "Snakefile")


def test_a_new_scale_plans_with_the_default_resources(project, tmp_path):
    out = run(project, tmp_path, "-n", "-p", "--config", *ONE_RUN, "robustness=false")
    assert out.returncode == 0, out.stderr[-3000:]
    jobs = planned_jobs(out.stdout)
    assert (jobs["evolve"], jobs["replay"], jobs["aggregate"]) == (1, 1, 1)
    assert f"scale=tiny workers=1 out={RUN} >" in out.stdout
    # 60 core-minutes, one thread; memory for the run and its one worker
    assert "runtime=60" in out.stdout and "mem_mb=1536" in out.stdout


def test_a_new_scale_runs_through_snakemake(project, tmp_path):
    summary = "data/summary/pybullet/paper/tiny/finals.parquet"
    out = run(project, tmp_path, "--cores", "1", "--config", *ONE_RUN, "--", summary)
    assert out.returncode == 0, out.stderr[-3000:]
    manifest = json.loads((tmp_path / RUN / "manifest.json").read_text())
    assert manifest["status"] == "complete" and manifest["evaluations"] == 300
    assert manifest["config"]["scale"] == "tiny" and manifest["config"]["sim"]["window"] == 0.32
    meta = json.loads((tmp_path / "data/summary/pybullet/paper/tiny/meta.json").read_text())
    assert meta["scale"] == "tiny"


def test_a_new_scale_without_seeds_of_its_own_is_one_line(project, tmp_path):
    out = run(project, tmp_path, "-n", "--config", "scale=tiny")
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.splitlines() == [
        "snakemake: error: seeds={smoke: 2,demo: 2,study: 5,window: 5,budget: 5,paper: 10} is "
        "not allowed: a count for the scale tiny (conf/sweep.yaml's seeds), or a list of seeds "
        "such as seeds=[0,1]"
    ]


def test_a_mistake_in_a_scales_jobs_file_is_one_line(project, tmp_path):
    folder, _ = project
    jobs = folder / "workflow" / "scales" / "tiny.yaml"
    jobs.write_text("core_minutes:\n  pybullet: soon\n")
    try:
        out = run(project, tmp_path, "-n", "--config", *ONE_RUN)
    finally:
        jobs.unlink()
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.splitlines() == [
        "snakemake: error: core_minutes.pybullet=soon is not allowed: an integer >= 1 "
        "(workflow/scales/tiny.yaml)"
    ]
