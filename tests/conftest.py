"""Shared fixtures: a simulator costs a URDF load and 3 s of settling to build; tests share them."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga import robot
from hexapod_ga.config import InitConfig
from hexapod_ga.evaluation import EvaluationSettings, GaitEvaluator
from hexapod_ga.operators import random_chromosomes


@pytest.fixture(scope="session")
def evaluator():
    """The default simulator (paper window, default physics), all legs working."""
    with GaitEvaluator(EvaluationSettings()) as ev:
        yield ev


@pytest.fixture(scope="session")
def random_genomes() -> np.ndarray:
    """20 seeded random genomes, drawn as the GA's initial population is."""
    return random_chromosomes((20, robot.N_LEGS), InitConfig(), np.random.default_rng(7))
