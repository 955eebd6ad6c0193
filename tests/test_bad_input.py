"""Bad input to the simulator gets an error that names the problem."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga.config import robot
from hexapod_ga.config.settings import SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.sim import open_simulator


def test_genome_of_the_wrong_shape(evaluator):
    with pytest.raises(ValueError, match=r"genome has shape \(6, 9\); expected \(6, 3, 3\)"):
        evaluator.fitness(np.zeros((6, 9)))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_genome_with_a_non_finite_value(evaluator, bad):
    genome = robot.mantis().standing_genome()
    genome[2, 1, robot.PHASE] = bad
    with pytest.raises(ValueError, match=r"non-finite value .* at RA femur phi"):
        evaluator.fitness(genome)


@pytest.mark.parametrize("leg", [6, -1, 17])
def test_ablated_leg_outside_0_to_5(leg):
    with pytest.raises(ValueError, match=rf"ablate={leg} is not a leg; allowed: none or 0-5"):
        EvaluationSettings(ablate=leg)


def test_ablated_leg_that_is_not_an_integer():
    with pytest.raises(ValueError, match=r"ablate='2' is not a leg; allowed: none or 0-5"):
        EvaluationSettings(ablate="2")


def test_unknown_ablation_mode():
    with pytest.raises(
        ValueError, match=r"ablate_mode='broken' is not known; allowed: locked, limp, lifted"
    ):
        EvaluationSettings(ablate=1, ablate_mode="broken")


@pytest.mark.sim
def test_missing_urdf(tmp_path):
    missing = tmp_path / "nowhere" / "mantis.urdf"
    with pytest.raises(FileNotFoundError, match=r"robot model not found: .*nowhere/mantis.urdf"):
        GaitEvaluator(EvaluationSettings(), urdf_path=missing)


@pytest.mark.sim
def test_physics_step_that_does_not_divide_the_control_step():
    with pytest.raises(ValueError, match=r"sim.physics_step=0.005 must divide"):
        open_simulator(SimConfig(physics_step=0.005))
