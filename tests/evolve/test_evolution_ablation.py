"""With a leg disabled, its genes change no fitness, whatever the strategy (real simulator)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hexapod_ga.config.settings import AblateMode, GAConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings
from hexapod_ga.evaluate.pool import Evaluator
from hexapod_ga.evolve.strategies import make_strategy
from hexapod_ga.evolve.strategies.centralized import CentralizedConfig
from hexapod_ga.evolve.strategies.coev import CoevConfig
from hexapod_ga.evolve.strategies.decentralized import DecentralizedConfig

pytestmark = [pytest.mark.slow, pytest.mark.sim]
LEG = 3


@pytest.fixture(scope="module", params=list(AblateMode))
def evaluator(request):
    sim = replace(SimConfig(), window=1.0)
    with Evaluator(EvaluationSettings(sim=sim, ablate=LEG, ablate_mode=request.param)) as ev:
        yield ev


@pytest.mark.parametrize("config", [DecentralizedConfig(), CoevConfig(), CentralizedConfig()])
def test_disabled_legs_genes_change_no_fitness(evaluator, config):
    strategy = make_strategy(config, GAConfig(), LEG, np.random.default_rng(3))
    genomes = np.array(strategy.ask().genomes[:12])
    fitness = evaluator.evaluate(genomes)
    scrambled = genomes.copy()
    rng = np.random.default_rng(99)
    scrambled[:, LEG] = rng.uniform(0.0, 1.0, scrambled[:, LEG].shape)
    np.testing.assert_array_equal(evaluator.evaluate(scrambled), fitness)
    # and the genes of a working leg do matter
    changed = genomes.copy()
    changed[:, (LEG + 1) % 6] = rng.uniform(0.0, 1.0, changed[:, 0].shape)
    assert not np.array_equal(evaluator.evaluate(changed), fitness)
