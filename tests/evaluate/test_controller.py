"""The CPG keeps its promises: ranges, the 5-degree rate limit, the held pose of a disabled leg."""

from __future__ import annotations

import re

import numpy as np
import pytest

from hexapod_ga.config import robot
from hexapod_ga.config.settings import AblateMode, ControllerConfig
from hexapod_ga.evaluate.controller import motor_plan, oscillator_angles, rate_limit

FIVE_DEG = np.deg2rad(5.0)


def plan(genome, **kw):
    args = dict(
        controller=ControllerConfig(), control_step=0.032, settle_steps=10, window_steps=625
    )
    args.update(kw)
    return motor_plan(genome, **args)


def test_oscillator_is_the_papers_equation():
    genome = np.zeros(robot.mantis().genome_shape)
    genome[2, 1] = [0.3, 1.0, 0.4]  # RA femur: A, phi, O
    t = np.array([0.0, 0.25, 1.3])
    angles = oscillator_angles(genome, t, 0.5)
    np.testing.assert_allclose(angles[:, 2, 1], 0.3 * np.sin(2 * np.pi * 0.5 * t + 1.0) + 0.4)
    assert np.all(angles[:, 0, 0] == 0.0)


def test_rate_limit_clips_each_step_against_the_step_before():
    desired = np.array([[1.0], [1.0], [-1.0], [0.05]])
    out = rate_limit(desired, np.array([0.0]), 0.1)
    np.testing.assert_allclose(out[:, 0], [0.1, 0.2, 0.1, 0.05])


def test_commands_stay_in_range_and_change_at_most_five_degrees(random_genomes):
    wild = random_genomes.copy()
    wild[..., robot.AMPLITUDE] *= 8  # amplitudes far beyond the ranges
    for genome in wild:
        targets = plan(genome).targets.reshape(-1, 6, 3)
        assert np.all(targets >= robot.JOINT_LOWER - 1e-12)
        assert np.all(targets <= robot.JOINT_UPPER + 1e-12)
        steps = np.diff(np.concatenate([robot.mantis().standing_pose[None], targets]), axis=0)
        assert np.abs(steps).max() <= FIVE_DEG + 1e-12


def test_settling_moves_from_standing_towards_the_gaits_start():
    genome = robot.mantis().standing_genome()
    genome[:, 1, robot.OFFSET] = 0.5  # femurs 0.3 rad below standing
    p = plan(genome, settle_steps=10)
    femur = p.targets.reshape(-1, 6, 3)[:, 0, 1]
    assert femur[0] == pytest.approx(robot.STANDING_FEMUR - FIVE_DEG)
    assert femur[p.settle_steps] == pytest.approx(0.5)  # reached within 10 steps of 5 deg


@pytest.mark.parametrize("mode", list(AblateMode))
def test_disabled_leg_ignores_its_genes(mode, random_genomes):
    a, b = random_genomes[0].copy(), random_genomes[0].copy()
    b[4] = random_genomes[1][4]
    pa, pb = plan(a, ablate=4, ablate_mode=mode), plan(b, ablate=4, ablate_mode=mode)
    np.testing.assert_array_equal(pa.targets, pb.targets)
    held = robot.mantis().lifted_pose if mode is AblateMode.lifted else robot.mantis().standing_pose
    np.testing.assert_allclose(pa.targets.reshape(-1, 6, 3)[-1, 4], held[4])
    torque = pa.max_torque.reshape(6, 3)
    rated = np.tile(robot.JOINT_MAX_TORQUE, (6, 1))
    others = [0, 1, 2, 3, 5]
    np.testing.assert_array_equal(torque[others], rated[others])
    if mode is AblateMode.limp:
        assert np.all(torque[4] == 0)
    elif mode is AblateMode.locked:
        np.testing.assert_array_equal(torque[4], robot.LOCKED_TORQUE_FACTOR * rated[4])
    else:
        np.testing.assert_array_equal(torque[4], rated[4])


def test_recorded_trace_keeps_the_controllers_promises(evaluator, random_genomes):
    """Commanded inside the ranges, <= 5 deg per step; measured follows within tolerance.

    The motor law is velocity = 10/s x error, so a command ramping at the 5-degree limit
    (2.7 rad/s) is followed with a lag of at most 2.7 / 10 rad = 15.6 deg while the motor is not
    torque-limited. A random gait may push a foot into the ground harder than the Webots torques
    allow; the joint then lags further (up to ~35 deg seen) until the load eases. Tolerance, per
    random gait: RMS error under 5 deg and 95 % of samples within 15 deg; for the reference
    tripod, every sample within 10 deg.
    """
    for genome in random_genomes[:3]:
        _, rollout = evaluator.rollout(genome, record=True)
        tr = rollout.traces
        assert tr.commanded.shape == (625, 6, 3)
        assert np.all(tr.commanded >= robot.JOINT_LOWER - 1e-12)
        assert np.all(tr.commanded <= robot.JOINT_UPPER + 1e-12)
        assert np.abs(np.diff(tr.commanded, axis=0)).max() <= FIVE_DEG + 1e-12
        error = np.rad2deg(np.abs(tr.measured - tr.commanded))
        assert np.sqrt(np.mean(error**2)) < 5.0
        assert np.percentile(error, 95) < 15.0
    _, rollout = evaluator.rollout(robot.mantis().reference_gait(), record=True)
    tr = rollout.traces
    assert np.rad2deg(np.abs(tr.measured - tr.commanded)).max() < 10.0


@pytest.mark.parametrize("mode", list(AblateMode))
def test_a_failed_leg_alone_is_the_same_plan_as_that_leg_disabled(mode, random_genomes):
    genome = random_genomes[2]
    failed = plan(genome, failed=((2, mode),))
    disabled = plan(genome, ablate=2, ablate_mode=mode)
    np.testing.assert_array_equal(failed.targets, disabled.targets)
    np.testing.assert_array_equal(failed.max_torque, disabled.max_torque)


def test_a_failed_leg_on_top_of_the_disabled_one_keeps_each_legs_own_mode(random_genomes):
    a, b = random_genomes[0].copy(), random_genomes[0].copy()
    b[[1, 4]] = random_genomes[1][[1, 4]]  # the genes of both disabled legs differ
    kw = dict(ablate=4, ablate_mode=AblateMode.locked, failed=((1, AblateMode.limp),))
    pa, pb = plan(a, **kw), plan(b, **kw)
    np.testing.assert_array_equal(pa.targets, pb.targets)
    last = pa.targets.reshape(-1, 6, 3)[-1]
    np.testing.assert_allclose(last[[1, 4]], robot.mantis().standing_pose[[1, 4]])
    torque = pa.max_torque.reshape(6, 3)
    rated = np.tile(robot.JOINT_MAX_TORQUE, (6, 1))
    assert np.all(torque[1] == 0)  # limp
    np.testing.assert_array_equal(torque[4], robot.LOCKED_TORQUE_FACTOR * rated[4])  # locked
    np.testing.assert_array_equal(torque[[0, 2, 3, 5]], rated[[0, 2, 3, 5]])
    # the working legs follow their genes as with leg 4 alone disabled
    alone = plan(a, ablate=4).targets.reshape(-1, 6, 3)
    np.testing.assert_array_equal(
        pa.targets.reshape(-1, 6, 3)[:, [0, 2, 3, 5]], alone[:, [0, 2, 3, 5]]
    )


@pytest.mark.parametrize(
    ("failed", "said"),
    [
        (((4, "limp"),), "other than the disabled leg (ablate=4)"),
        (((1, "limp"), (1, "locked")), "once"),
        (((6, "limp"),), "failed leg=6 is not a leg; allowed: 0-5"),
        (((True, "limp"),), "failed leg=True is not a leg; allowed: 0-5"),
        (((1, "broken"),), "failed mode='broken' is not known; allowed: locked, limp, lifted"),
        ((1,), "failed=1 is not a (leg, mode) pair"),
    ],
)
def test_a_bad_failed_leg_is_refused_naming_what_is_allowed(failed, said, random_genomes):
    with pytest.raises(ValueError, match=re.escape(said)):
        plan(random_genomes[0], ablate=4, failed=failed)
