"""The Snakemake workflow: lint, the jobs it plans, its profiles, its sweep's schema, and its
report jobs on made-up runs of two engines and two fitnesses.

The whole pipeline, with the real physics, is run by tests/workflow/test_pipeline.py."""

from __future__ import annotations

import re

import pytest
from support.workflow import (
    REPO,
    SLURM_PROFILE,
    SMOKE_PIPELINE,
    SWEEP_STRATEGIES,
    planned_jobs,
    snakemake,
)

from hexapod_ga.evolve.strategies import strategy_names

pytestmark = pytest.mark.pipeline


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
        "findings": 1,
        "figures": 1,
        "all": 1,
    }
    # engine, fitness, scale: the paper's fitness at the paper's scale
    assert "out=data/runs/pybullet/paper/paper/coev/ablate-3/seed-9 >" in out.stdout
    assert "data/runs/pybullet/paper/paper/coev/ablate-3/seed-9/checkpoint.pkl" not in out.stdout


def test_default_scale_is_demo_with_two_seeds(tmp_path):
    out = snakemake("-n", "-p", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert planned_jobs(out.stdout)["evolve"] == 3 * 7 * 2
    assert "scale=demo" in out.stdout and "seed-2" not in out.stdout
    # PyBullet, the reference, is the default engine, and the paper's fitness the default one
    assert out.stdout.count("python -m hexapod_ga sim.engine=pybullet fitness=paper ") == 3 * 7 * 2
    assert "mujoco" not in out.stdout and "walking" not in out.stdout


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
        "out=data/runs/mujoco/paper/smoke/coev/ablate-2/seed-1"
        " > data/logs/evolve/mujoco/paper/smoke/coev/ablate-2/seed-1.log" in out.stdout
    )
    assert "--engine mujoco --fitness paper --scale smoke" in out.stdout  # aggregate
    assert "data/summary/mujoco/paper/smoke/finals.parquet" in out.stdout
    assert "pybullet" not in out.stdout


def two_settings_planned(tmp_path, setting: str):
    """The dry run of the smoke sweep of two settings (``engine=[...]`` or ``fitness=[...]``):
    both sweeps planned, one report; its output and its evolve commands."""
    out = snakemake("-n", "-p", "--config", "scale=smoke", setting, cwd=tmp_path)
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
    return out, commands


def test_two_engines_plan_both_sweeps_and_one_report(tmp_path):
    out, commands = two_settings_planned(tmp_path, "engine=[pybullet,mujoco]")
    for engine in ("pybullet", "mujoco"):
        mine = [c for c in commands if f"sim.engine={engine} " in c]
        assert len(mine) == 42 and all(f"out=data/runs/{engine}/paper/smoke/" in c for c in mine)
    # the report reads both summaries, PyBullet's first
    assert (
        "--meta data/summary/pybullet/paper/smoke/meta.json"
        " data/summary/mujoco/paper/smoke/meta.json" in out.stdout
    )


def test_two_fitnesses_plan_both_sweeps_and_one_report(tmp_path):
    out, commands = two_settings_planned(tmp_path, "fitness=[walking,paper]")
    for fitness in ("paper", "walking"):
        mine = [c for c in commands if f" fitness={fitness} " in c]
        assert len(mine) == 42, fitness
        assert all(f"out=data/runs/pybullet/{fitness}/smoke/" in c for c in mine), fitness
        assert f"--engine pybullet --fitness {fitness} --scale smoke" in out.stdout
        assert f"data/logs/evolve/pybullet/{fitness}/smoke/coev/ablate-2/seed-1.log" in out.stdout
    # the report reads both summaries, the paper's fitness first however they were listed
    assert (
        "--meta data/summary/pybullet/paper/smoke/meta.json"
        " data/summary/pybullet/walking/smoke/meta.json" in out.stdout
    )
    assert (
        "--summary-in data/summary/pybullet/paper/smoke/gait_runs.parquet"
        " data/summary/pybullet/paper/smoke/contacts.parquet"
        " --summary-in data/summary/pybullet/walking/smoke/gait_runs.parquet" in out.stdout
    )


def test_the_pipeline_tests_sweep_makes_every_kind_of_output(tmp_path):
    """test_pipeline.py's sweep (support.workflow.SMOKE_PIPELINE): every strategy, leg 2
    disabled, the smoke scale's seeds, both fitnesses: 12 runs and replays and robustness tests,
    each setting's three summaries, the three tables and the figures."""
    out = snakemake("-n", "-p", *SMOKE_PIPELINE, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert planned_jobs(out.stdout) == {
        "evolve": 12,
        "replay": 12,
        "robustness": 12,
        "aggregate": 2,
        "gaits_summary": 2,
        "robustness_summary": 2,
        "table": 1,
        "gaits_table": 1,
        "robustness_table": 1,
        "findings": 1,
        "figures": 1,
    }
    commands = evolve_commands(out.stdout)
    for strategy in SWEEP_STRATEGIES:
        assert sum(f"strategy={strategy} ablate=2 " in c for c in commands) == 4
    assert not any("ablate=none" in c for c in commands)


def test_the_hydra_default_run_folder_is_the_workflows(tmp_path):
    from hydra import compose, initialize_config_dir

    from hexapod_ga.evolve.compose import register_configs

    register_configs()
    with initialize_config_dir(str(REPO / "conf"), version_base=None):
        overrides = ["sim.engine=mujoco", "scale=smoke", "strategy=coev", "ablate=2", "seed=1"]
        cfg = compose("config", overrides)
        walking = compose("config", [*overrides, "fitness=walking"])
    out = snakemake(
        "-n",
        "-p",
        "--config",
        "scale=smoke",
        "engine=mujoco",
        "fitness=[paper,walking]",
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr
    assert f"out={cfg.out} >" in out.stdout and f"out={walking.out} >" in out.stdout
    assert cfg.out == "data/runs/mujoco/paper/smoke/coev/ablate-2/seed-1"
    assert walking.out == "data/runs/mujoco/walking/smoke/coev/ablate-2/seed-1"


def test_robustness_false_leaves_the_post_evolution_tests_out_of_the_sweep(tmp_path):
    out = snakemake("-n", "-p", "--config", "scale=smoke", "robustness=false", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    jobs = planned_jobs(out.stdout)
    assert jobs["evolve"] == jobs["replay"] == 42
    assert not {"robustness", "robustness_summary", "robustness_table"} & set(jobs)
    assert "hexapod_ga.robustness" not in out.stdout
    assert (
        "hexapod_ga.report.tables.robustness_summary" not in out.stdout
        and "robustness.tex" not in out.stdout
    )
    # the default keeps them, and the figures job then draws the robustness figures too
    default = snakemake("-n", "-p", "--config", "scale=smoke", cwd=tmp_path)
    assert planned_jobs(default.stdout)["robustness"] == 42
    assert "python -m hexapod_ga.report.tables.robustness_summary --summary-in" in default.stdout


def test_a_strategy_outside_the_registry_stops_the_sweep_naming_the_registered_ones(tmp_path):
    out = snakemake("-n", "--config", "strategies=[coev,nope]", cwd=tmp_path)
    assert out.returncode == 2
    allowed = ", ".join(strategy_names())
    errors = [line for line in out.stderr.splitlines() if "error" in line]
    assert errors == [f"snakemake: error: strategies=[coev,nope] is not allowed: one of {allowed}"]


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
    assert "workers=8 out=data/runs/pybullet/paper/paper/" in out.stdout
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
    scales = sorted(p.stem for p in (REPO / "conf" / "scale").glob("*.yaml"))
    assert f"scale=huge is not allowed: one of {', '.join(scales)}" in said


def test_three_leg_counts_plan_each_robots_runs_and_six_legs_keep_their_paths(tmp_path):
    config = ["scale=smoke", "legs=[8,4,6]", "conditions=[none,2,5]"]
    out = snakemake("-n", "-p", "--config", *config, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    jobs = planned_jobs(out.stdout)
    # 3 strategies x 2 seeds x conditions: four legs have no leg 5
    assert (jobs["evolve"], jobs["aggregate"], jobs["gaits_summary"]) == (3 * 2 * 8, 3, 3)
    commands = evolve_commands(out.stdout)
    six = [c for c in commands if "robot.legs" not in c]
    assert len(six) == 18 and all(
        "out=data/runs/pybullet/paper/smoke/coev" in c or "/smoke/coev/" not in c for c in six
    )
    assert all("/legs-" not in c for c in six)
    for legs, runs in ((4, 12), (8, 18)):
        mine = [c for c in commands if f" robot.legs={legs} " in c]
        assert len(mine) == runs
        assert all(f"out=data/runs/pybullet/paper/smoke/legs-{legs}/" in c for c in mine)
    assert not any("legs-4/coev/ablate-5" in c for c in commands)
    assert "--scale smoke --legs 8 --curves data/summary/pybullet/paper/smoke/legs-8/" in out.stdout
    assert "--scale smoke --curves data/summary/pybullet/paper/smoke/curves.parquet" in out.stdout
    # the report reads every leg count's summary, fewest legs first
    assert (
        "--meta data/summary/pybullet/paper/smoke/legs-4/meta.json"
        " data/summary/pybullet/paper/smoke/meta.json"
        " data/summary/pybullet/paper/smoke/legs-8/meta.json" in out.stdout
    )


def list_mistake(key: str, value: str, allowed: str, example: str) -> tuple[list[str], str]:
    """A sweep key that takes one value or a list of distinct ones, given ``value``: the config
    and the one line it gets."""
    return (
        [f"{key}={value}"],
        f"{key}={value} is not allowed: {allowed}, or a list of distinct ones"
        f" such as {key}=[{example}]",
    )


# (the --config values, the one line naming the key, the value and what is allowed)
ONE_LINE_MISTAKES = [
    *(
        list_mistake("engine", value, "pybullet or mujoco", "pybullet,mujoco")
        for value in ("bullet", "[pybullet,bullet]", "[mujoco,mujoco]", "[]")
    ),
    *(
        list_mistake("fitness", value, "paper or walking", "paper,walking")
        for value in ("running", "[paper,running]", "[walking,walking]", "[]")
    ),
    (["robustness=maybe"], "robustness=maybe is not allowed: true or false"),
    (["legs=5"], "legs=5 is not allowed: 4 or 6 or 8, or a list of distinct ones such as"),
    (["legs=[4,4]"], "legs=[4,4] is not allowed: 4 or 6 or 8, or a list of distinct ones"),
    (
        ["legs=4", "conditions=[none,5]"],
        "conditions=[none,5] is not allowed with legs=4: none or a leg index 0-3",
    ),
]


@pytest.mark.parametrize(
    ("config", "message"), ONE_LINE_MISTAKES, ids=[" ".join(c) for c, _ in ONE_LINE_MISTAKES]
)
def test_a_bad_sweep_value_is_one_line_naming_the_key_the_value_and_the_choices(
    tmp_path, config, message
):
    out = snakemake("-n", "--config", *config, cwd=tmp_path)
    assert out.returncode != 0
    said = out.stdout + out.stderr
    assert said.count(message) == 1, said
    assert "Job stats" not in said
