"""The Snakemake workflow: lint, the jobs it plans, its profiles, its sweep's schema, and its
report jobs on made-up runs of two engines.

The whole pipeline, with the real physics, is run by tests/test_pipeline.py."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import fabricate
import pandas as pd
import pytest
import yaml
from test_report import CELL, compile_latex, table_blocks

from hexapod_ga import robot
from hexapod_ga.config import Engine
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
        "replay": 210,
        "robustness": 210,
        "aggregate": 1,
        "gaits_summary": 1,
        "robustness_summary": 1,
        "table": 1,
        "gaits_table": 1,
        "robustness_table": 1,
        "figures": 1,
        "all": 1,
    }
    assert "out=data/runs/pybullet/paper/coev/ablate-3/seed-9 >" in out.stdout
    assert "data/runs/pybullet/paper/coev/ablate-3/seed-9/checkpoint.pkl" not in out.stdout


def test_default_scale_is_demo_with_two_seeds(tmp_path):
    out = snakemake("-n", "-p", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert planned_jobs(out.stdout)["evolve"] == 3 * 7 * 2
    assert "scale=demo" in out.stdout and "seed-2" not in out.stdout
    # PyBullet, the reference, is the default engine
    assert out.stdout.count("python -m hexapod_ga sim.engine=pybullet ") == 3 * 7 * 2
    assert "mujoco" not in out.stdout


def evolve_commands(output: str) -> list[str]:
    """The shell commands of the planned `evolve` jobs."""
    return re.findall(r"python -m hexapod_ga \w[\w.]*=.*$", output, re.M)


def test_engine_mujoco_plans_mujoco_folders_and_passes_the_engine(tmp_path):
    out = snakemake("-n", "-p", "--config", "scale=smoke", "engine=mujoco", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert planned_jobs(out.stdout)["evolve"] == 42
    commands = evolve_commands(out.stdout)
    assert len(commands) == 42 and all("sim.engine=mujoco " in c for c in commands)
    # the folder Snakemake expects is the one the run writes: Hydra's default `out`
    assert (
        "out=data/runs/mujoco/smoke/coev/ablate-2/seed-1"
        " > data/logs/evolve/mujoco/smoke/coev/ablate-2/seed-1.log" in out.stdout
    )
    assert "--engine mujoco --scale smoke" in out.stdout  # aggregate
    assert "data/summary/mujoco/smoke/finals.parquet" in out.stdout
    assert "pybullet" not in out.stdout


def test_two_engines_plan_both_sweeps_and_one_report(tmp_path):
    out = snakemake("-n", "-p", "--config", "scale=smoke", "engine=[pybullet,mujoco]", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    jobs = planned_jobs(out.stdout)
    assert (jobs["evolve"], jobs["replay"], jobs["aggregate"], jobs["gaits_summary"]) == (
        84,
        84,
        2,
        2,
    )
    assert (jobs["table"], jobs["gaits_table"], jobs["figures"]) == (1, 1, 1)
    commands = evolve_commands(out.stdout)
    for engine in ("pybullet", "mujoco"):
        mine = [c for c in commands if f"sim.engine={engine} " in c]
        assert len(mine) == 42 and all(f"out=data/runs/{engine}/smoke/" in c for c in mine)
    # the report reads both summaries, PyBullet's first
    assert (
        "--meta data/summary/pybullet/smoke/meta.json data/summary/mujoco/smoke/meta.json"
        in out.stdout
    )


def test_the_hydra_default_run_folder_is_the_workflows(tmp_path):
    from hydra import compose, initialize_config_dir

    from hexapod_ga.cli_config import register_configs

    register_configs()
    with initialize_config_dir(str(REPO / "conf"), version_base=None):
        cfg = compose(
            "config",
            ["sim.engine=mujoco", "scale=smoke", "strategy=coev", "ablate=2", "seed=1"],
        )
    out = snakemake("-n", "-p", "--config", "scale=smoke", "engine=mujoco", cwd=tmp_path)
    assert f"out={cfg.out} >" in out.stdout
    assert cfg.out == "data/runs/mujoco/smoke/coev/ablate-2/seed-1"


@pytest.mark.parametrize(
    ("value", "shown"),
    [
        ("bullet", "engine=bullet"),
        ("[pybullet,bullet]", "engine=[pybullet,bullet]"),
        ("[mujoco,mujoco]", "engine=[mujoco,mujoco]"),
        ("[]", "engine=[]"),
    ],
)
def test_a_bad_engine_is_one_line_naming_the_key_the_value_and_the_choices(tmp_path, value, shown):
    out = snakemake("-n", "--config", f"engine={value}", cwd=tmp_path)
    assert out.returncode != 0
    said = out.stdout + out.stderr
    message = (
        f"{shown} is not allowed: pybullet or mujoco, or a list of distinct ones"
        " such as engine=[pybullet,mujoco]"
    )
    assert said.count(message) == 1, said
    assert "Job stats" not in said


def test_the_sweep_schema_allows_the_engines_the_config_knows():
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "sweep.schema.yaml").read_text())
    assert schema["$defs"]["engine"]["enum"] == [engine.value for engine in Engine]
    assert list(labels.ENGINES) == [engine.value for engine in Engine]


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
    assert "workers=8 out=data/runs/pybullet/paper/" in out.stdout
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


# -- the report jobs on made-up runs ----------------------------------------------------------
SMALL_SWEEP = ("scale=smoke", "strategies=[decentralized,coev]", "conditions=[none,2]")


@pytest.mark.slow  # Snakemake's report jobs on two engines, and pdflatex: ~13 s
def test_report_of_two_engines_and_its_rebuild_when_the_engines_change(tmp_path):
    """Made-up complete runs of both engines in their workflow folders (2 strategies x 2
    conditions x 2 seeds each): Snakemake summarises each engine and tabulates both; the table
    is rebuilt when the configured engines change, and not otherwise."""
    for engine in labels.ENGINES:
        for strategy in ("decentralized", "coev"):
            for ablate in ("none", "2"):
                for seed in (0, 1):
                    folder = f"data/runs/{engine}/smoke/{strategy}/ablate-{ablate}/seed-{seed}"
                    fabricate.fabricate_run(
                        tmp_path / folder, strategy, ablate, seed, scale="smoke", engine=engine
                    )
    both = (*SMALL_SWEEP, "engine=[pybullet,mujoco]")
    built = snakemake("--cores", "1", "--config", *both, "--", "reports/results.tex", cwd=tmp_path)
    assert built.returncode == 0, built.stderr[-3000:]
    assert "rule evolve" not in built.stdout + built.stderr  # the runs are complete

    tex = tmp_path / "reports" / "results.tex"
    blocks = table_blocks(tex.read_text())
    assert list(blocks) == ["PyBullet", "MuJoCo"]
    for engine, name in zip(labels.ENGINES, blocks, strict=True):
        finals = pd.read_parquet(tmp_path / f"data/summary/{engine}/smoke/finals.parquet")
        assert set(finals["engine"]) == {engine} and len(finals) == 8
        values = finals.query("strategy == 'coev' and ablate == '2'")["best_fitness_common"]
        cell = CELL.fullmatch(blocks[name][labels.condition_label("2")][2])
        assert cell and cell["mean"] == f"{values.mean():.2f}"
    (tmp_path / "latex").mkdir()
    compiled = compile_latex(tex, tmp_path / "latex")
    assert compiled.returncode == 0, compiled.stdout[-3000:]

    def planned(*config: str) -> dict[str, int]:
        out = snakemake("-n", "--config", *config, "--", "reports/results.tex", cwd=tmp_path)
        assert out.returncode == 0, out.stderr[-3000:]
        said = out.stdout + out.stderr
        return {} if "Nothing to be done" in said else planned_jobs(out.stdout)

    assert planned(*both) == {}
    # one engine fewer: the same summaries, another table
    assert planned(*SMALL_SWEEP, "engine=mujoco") == {"table": 1}
    assert planned(*SMALL_SWEEP, "engine=[mujoco,pybullet]") == {}  # the order does not count
