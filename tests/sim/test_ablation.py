"""A disabled leg: `locked` holds its pose, `limp` swings, `lifted` stays off the ground."""

from __future__ import annotations

import numpy as np
import pytest
from support.workflow import ENGINES

from hexapod_ga.config import robot
from hexapod_ga.config.settings import AblateMode, SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator

pytestmark = [pytest.mark.slow, pytest.mark.sim]
ONE_DEG = np.deg2rad(1.0)


@pytest.fixture(scope="module", params=ENGINES)
def evaluators(request):
    """Simulators with one leg disabled, made on demand, for each engine."""
    made = {}
    sim = SimConfig(engine=request.param)

    def get(leg: int, mode: AblateMode) -> GaitEvaluator:
        if (leg, mode) not in made:
            settings = EvaluationSettings(sim=sim, ablate=leg, ablate_mode=mode)
            made[leg, mode] = GaitEvaluator(settings)
        return made[leg, mode]

    yield get
    for ev in made.values():
        ev.close()


@pytest.mark.parametrize("leg", range(robot.mantis().legs))
def test_locked_leg_holds_standing_pose_and_ignores_its_genes(leg, evaluators):
    ev = evaluators(leg, AblateMode.locked)
    gait = robot.mantis().reference_gait()
    fitness, rollout = ev.rollout(gait, record=True)
    measured = rollout.traces.measured[:, leg]
    assert np.abs(measured - robot.mantis().standing_pose[leg]).max() < ONE_DEG
    other = gait.copy()
    other[leg] = np.random.default_rng(leg).uniform(-1, 1, (3, 3))
    other[leg, :, robot.AMPLITUDE] = np.abs(other[leg, :, robot.AMPLITUDE])
    assert ev.fitness(other) == fitness
    assert fitness > 0.5  # the other five legs still carry it forward


def test_limp_leg_gets_no_torque_and_swings_free(evaluators):
    leg = 1  # RM, a middle leg
    fitness, rollout = evaluators(leg, AblateMode.limp).rollout(
        robot.mantis().reference_gait(), record=True
    )
    tr = rollout.traces
    # commanded to the standing pose, but nothing holds it: the leg is pushed far from it
    np.testing.assert_allclose(
        tr.commanded[:, leg], np.broadcast_to(robot.mantis().standing_pose[leg], (625, 3))
    )
    deviation = np.abs(tr.measured[:, leg] - robot.mantis().standing_pose[leg]).max(axis=0)
    assert deviation.max() > np.deg2rad(10)
    # a limp leg moves; a locked one under the same gait does not
    _, locked = evaluators(leg, AblateMode.locked).rollout(
        robot.mantis().reference_gait(), record=True
    )
    assert (
        np.abs(locked.traces.measured[:, leg] - robot.mantis().standing_pose[leg]).max() < ONE_DEG
    )
    # its joints stay inside the URDF limits
    assert np.all(tr.measured[:, leg] >= robot.JOINT_LOWER - 0.02)
    assert np.all(tr.measured[:, leg] <= robot.JOINT_UPPER + 0.02)


@pytest.mark.parametrize("leg", [0, 4])
def test_lifted_leg_is_folded_up_and_never_touches_the_ground(leg, evaluators):
    _, rollout = evaluators(leg, AblateMode.lifted).rollout(
        robot.mantis().reference_gait(), record=True
    )
    tr = rollout.traces
    assert not tr.foot_contact[:, leg].any()
    # the fold (25 deg of tibia at 5 deg per step) is done within the window's first half second
    assert np.abs(tr.measured[16:, leg] - robot.mantis().lifted_pose[leg]).max() < ONE_DEG
    others = [i for i in range(6) if i != leg]
    assert tr.foot_contact[:, others].any(axis=0).all()
