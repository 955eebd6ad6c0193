"""Shared fixtures: a simulator costs a URDF load and 3 s of settling to build; tests share them."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine, InitConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evolve.operators import random_chromosomes

ENGINES = [engine.value for engine in Engine]


@pytest.fixture(scope="session", params=ENGINES)
def evaluator(request):
    """The default simulator of each engine (paper window, default physics), all legs working.

    Every test that takes it runs once per engine: the physical tests hold under both.
    """
    with GaitEvaluator(EvaluationSettings(sim=SimConfig(engine=request.param))) as ev:
        yield ev


@pytest.fixture(scope="session")
def random_genomes() -> np.ndarray:
    """20 seeded random genomes, drawn as the GA's initial population is."""
    return random_chromosomes((20, robot.N_LEGS), InitConfig(), np.random.default_rng(7))


# The smallest sweep that still makes every kind of output (issue 14): the smoke scale, its 2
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


@pytest.fixture(scope="session")
def smoke_pipeline(tmp_path_factory):
    """`snakemake --cores 2 --config scale=smoke 'conditions=[none,2]'
    'fitness=[paper,walking]' -- reports/figures` in an empty folder."""
    from test_workflow import snakemake  # the tests' Snakemake helper

    workdir = tmp_path_factory.mktemp("smoke")
    out = snakemake(*SMOKE_PIPELINE, cwd=workdir, timeout=3600)
    assert out.returncode == 0, out.stderr[-5000:]
    return workdir
