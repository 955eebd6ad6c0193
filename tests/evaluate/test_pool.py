"""The pool of simulators (hexapod_ga.evaluate.pool): the same evaluations whatever the number
of workers, and the CPU seconds of its simulations counted in whichever process ran them, so
that a run's ``cpu_time`` holds its workers' time as well as its own."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga.config.settings import InitConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings
from hexapod_ga.evaluate.pool import Evaluator
from hexapod_ga.evolve.operators import random_chromosomes

pytestmark = pytest.mark.sim

SETTINGS = EvaluationSettings(sim=SimConfig(window=1.0))
GENOMES = random_chromosomes((6, 6), InitConfig(), np.random.default_rng(3))


def evaluated(workers: int) -> tuple[list[float], float]:
    with Evaluator(SETTINGS, workers) as evaluator:
        assert evaluator.cpu_seconds == 0.0
        fitness = [e.fitness for e in evaluator.evaluate(GENOMES)]
        first = evaluator.cpu_seconds
        evaluator.evaluate(GENOMES[:2])
        assert evaluator.cpu_seconds > first > 0  # it adds up, batch after batch
        return fitness, first


def test_the_pool_counts_the_cpu_of_its_simulations_in_whichever_process_ran_them():
    alone, cpu_alone = evaluated(workers=1)
    pooled, cpu_pooled = evaluated(workers=2)
    assert pooled == alone
    # the same six simulations: the same CPU within a factor of two (the parent process, which
    # only waits for its workers, would count next to none of it)
    assert 0.5 < cpu_pooled / cpu_alone < 2.0
