"""Shared fixtures: a simulator costs a URDF load and 3 s of settling to build; tests share them."""

from __future__ import annotations

import numpy as np
import pytest
from support.workflow import ENGINES, SMOKE_PIPELINE, snakemake

from hexapod_ga.config import robot
from hexapod_ga.config.settings import InitConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evolve.operators import random_chromosomes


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


@pytest.fixture(scope="session")
def smoke_pipeline(tmp_path_factory):
    """`snakemake --cores 2 --config scale=smoke 'conditions=[none,2]'
    'fitness=[paper,walking]' -- reports/figures` in an empty folder."""

    workdir = tmp_path_factory.mktemp("smoke")
    out = snakemake(*SMOKE_PIPELINE, cwd=workdir, timeout=3600)
    assert out.returncode == 0, out.stderr[-5000:]
    return workdir
