"""The Mantis stands, walks, and every evaluation is bit-identical, in one process or two."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from hexapod_ga.config import robot

pytestmark = [pytest.mark.slow, pytest.mark.sim]


def test_standing_genome_stands_still(evaluator):
    fitness, rollout = evaluator.rollout(robot.mantis().standing_genome(), record=True)
    tr = rollout.traces
    assert tr.base_position[:, 2].min() >= 0.4  # body's centre at least 0.4 m up
    moved = np.linalg.norm(tr.base_position - rollout.gps[0], axis=1)
    assert moved.max() < 0.05
    assert fitness < 0.05
    assert tr.foot_contact.all()  # all six feet down the whole window


def test_reference_tripod_walks_and_beats_random_gaits(evaluator, random_genomes):
    tripod = evaluator.fitness(robot.mantis().reference_gait())
    randoms = np.array([evaluator.fitness(g) for g in random_genomes])
    print(f"tripod {tripod:.3f} m; median of 20 random genomes {np.median(randoms):.3f} m")
    assert tripod >= 2.0
    assert tripod > np.median(randoms)


def test_tripod_walks_forward_in_alternating_tripods(evaluator):
    fitness, rollout = evaluator.rollout(robot.mantis().reference_gait(), record=True)
    displacement = rollout.gps[-1] - rollout.gps[0]
    assert displacement[0] > 0.9 * fitness  # mostly along +x
    contact = rollout.traces.foot_contact[125:]  # after the first 4 s
    a, b = [0, 2, 4], [1, 3, 5]  # {RP, RA, LM} and {RM, LP, LA}
    # within a tripod the feet agree far more often than across the two tripods
    within = np.mean([np.mean(contact[:, i] == contact[:, j]) for i in a for j in a if i < j])
    across = np.mean([np.mean(contact[:, i] == contact[:, j]) for i in a for j in b])
    assert within > across + 0.3


def test_same_genome_twice_in_one_process_is_bit_identical(evaluator, random_genomes):
    first = evaluator.fitness(random_genomes[5])
    for g in random_genomes[:3]:  # simulate other gaits in between
        evaluator.fitness(g)
    assert evaluator.fitness(random_genomes[5]) == first


SNIPPET = """
import sys, numpy as np
from hexapod_ga.config.settings import InitConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evolve.operators import random_chromosomes
genomes = random_chromosomes((20, 6), InitConfig(), np.random.default_rng(7))
with GaitEvaluator(EvaluationSettings(sim=SimConfig(engine=sys.argv[1]))) as ev:
    print(ev.fitness(genomes[5]).hex())
"""


def test_same_genome_in_two_separate_processes_is_bit_identical(evaluator, random_genomes):
    here = evaluator.fitness(random_genomes[5])
    outs = [
        subprocess.run(
            [sys.executable, "-c", SNIPPET, evaluator.settings.sim.engine],
            capture_output=True,
            text=True,
            check=True,
        )
        for _ in range(2)
    ]
    values = [float.fromhex(o.stdout.strip().splitlines()[-1]) for o in outs]
    assert values == [here, here]
