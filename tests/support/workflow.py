"""Running the project's Snakefile in tests, and the sweeps the pipeline tests use."""

from __future__ import annotations

import re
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


# The smallest sweep that still makes every kind of output: the smoke scale, its 2
# seeds, all 3 strategies, all legs working and one leg disabled; passed with --config, so that
# conf/sweep.yaml stays the one sweep file. The pipeline tests run on it.
SMALL_SWEEP = ("scale=smoke", "conditions=[none,2]")


# The local smoke pipeline, under both fitnesses (24 runs: the two-fitness report), made once a
# session: tests/test_pipeline.py checks it and compares the interrupted and cluster pipelines'
# runs with its runs.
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
