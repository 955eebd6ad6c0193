"""Running the project's Snakefile in tests, and the sweeps the pipeline tests use."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

from hexapod_ga.config import choices, robot

REPO = robot.REPO_ROOT


SNAKEFILE = REPO / "Snakefile"


SNAKEMAKE = Path(sys.executable).with_name("snakemake")


DEFAULT_PROFILE = REPO / "workflow" / "profiles" / "default"


SLURM_PROFILE = REPO / "workflow" / "profiles" / "slurm"


def snakemake(
    *args: str,
    cwd: Path,
    env: dict | None = None,
    timeout: float = 600,
    snakefile: Path = SNAKEFILE,
):
    """Run Snakemake on the project's Snakefile (or ``snakefile``) in ``cwd``; targets go after
    ``--``."""
    return subprocess.run(
        [str(SNAKEMAKE), "-s", str(snakefile), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


# What a copy of the project needs to run its workflow: the Snakefile and its rules, the
# configs, the package and the robot's model.
PROJECT_PARTS = ("Snakefile", "workflow", "conf", "src", "urdf")


def copy_project(folder: Path) -> dict[str, str]:
    """Copy the project's workflow, configs, package and robot model into ``folder``; return
    the environment in which Snakemake and its jobs run the copy's package (``PYTHONPATH``:
    the package finds conf/ beside its src/, so a change to the copy's conf/ holds)."""
    for part in PROJECT_PARTS:
        source = REPO / part
        if source.is_dir():
            ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
            shutil.copytree(source, folder / part, ignore=ignore)
        else:
            shutil.copy2(source, folder / part)
    return {**os.environ, "PYTHONPATH": str(folder / "src")}


def planned_jobs(output: str) -> dict[str, int]:
    """The job counts of a dry run's summary table."""
    table = output.split("Job stats:")[1].split("total")[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


# The smallest sweep that still makes every kind of output: the smoke scale, its 2 seeds, all 3
# strategies, one condition (leg 2 disabled: the disabled leg's path through every stage, its
# locked-leg robustness tests included); passed with --config, so that conf/sweep.yaml stays the
# one sweep file. Every kind of figure and table is made with one condition as with seven (the
# seven-condition figures and tables are drawn from made-up runs in tests/report/test_figures.py
# and test_results_table.py); the MuJoCo pipeline of tests/workflow/test_pipeline.py runs the
# other condition, all legs working.
SMALL_SWEEP = ("scale=smoke", "conditions=[2]")


# The local smoke pipeline, under both fitnesses (12 runs: the two-fitness report), made once a
# session: tests/workflow/test_pipeline.py checks it and compares the interrupted pipeline's runs
# with its runs; tests/report/test_pieces.py joins it again from two pieces.
SMOKE_PIPELINE = (
    "--cores",
    "2",
    "--config",
    *SMALL_SWEEP,
    "fitness=[paper,walking]",
    "--",
    "reports/figures",
)


# The engines: the tests that simulate run once in each
ENGINES = list(choices.ENGINES)
# The strategies of the default sweep (conf/sweep.yaml): the runs the tests make up or make
SWEEP_STRATEGIES: tuple[str, ...] = tuple(
    yaml.safe_load((robot.REPO_ROOT / "conf" / "sweep.yaml").read_text())["strategies"]
)
