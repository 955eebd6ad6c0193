"""How an evaluation ends: the walking fitness's fall stop, and simulations that blow up.

Under the walking fitness an engine stops at the first control step where the robot has fallen,
and the fitness is the paper's distance up to that step; under either fitness a simulation that
blows up is stopped and failed (fitness 0, ``unstable``), never scored as a distance.
"""

from __future__ import annotations

import dataclasses
import logging

import numpy as np
import pandas as pd
import pytest

from hexapod_ga.config import robot
from hexapod_ga.config.settings import FallConfig, FitnessConfig, FitnessName
from hexapod_ga.evaluate.fitness import FAILED_FITNESS, max_horizontal_distance
from hexapod_ga.evaluate.gait_evaluator import GaitEvaluator
from hexapod_ga.replay.body_measures import tilt_deg
from hexapod_ga.runfolder import layout
from hexapod_ga.sim.simulator import (
    MAX_BODY_SPEED,
    EndCheck,
    Ending,
    MotorPlan,
    StopRule,
    up_axis_z,
)

WALKING = FitnessConfig(name=FitnessName.walking)
LINKS = ("RP_coxa_link", "RP_femur_link", "RP_foot")
FEET = (2,)


# -- the decision, on made-up states ----------------------------------------------------------
def test_a_tilt_past_the_limit_is_a_fall_and_one_below_is_not():
    check = EndCheck(StopRule(tilt_limit_deg=45.0), 0.032, LINKS, FEET)
    feet_down = lambda: [2]  # noqa: E731
    assert check.fall(float(np.cos(np.deg2rad(44.9))), feet_down) is None
    ending, detail = check.fall(float(np.cos(np.deg2rad(45.1))), feet_down)
    assert ending is Ending.tilt and "45.1 deg" in detail


def test_a_link_other_than_a_foot_on_the_ground_is_a_fall_named_by_the_link():
    check = EndCheck(StopRule(tilt_limit_deg=90.0), 0.032, LINKS, FEET)
    assert check.fall(1.0, lambda: [2, 2]) is None
    ending, detail = check.fall(1.0, lambda: [2, 1, -1])
    assert ending is Ending.contact and detail == "body, RP_femur_link touched the ground"


def test_contacts_are_not_asked_for_when_no_rule_needs_them():
    def touching():
        raise AssertionError("contacts asked for")

    check = EndCheck(StopRule(body_contact=False), 0.032, LINKS, FEET)
    assert check.fall(1.0, touching) is None
    assert EndCheck(None, 0.032, LINKS, FEET).fall(-1.0, touching) is None


def test_flight_ends_after_more_than_the_allowed_steps_in_the_air():
    check = EndCheck(StopRule(body_contact=False, max_flight_steps=2), 0.032, LINKS, FEET)
    assert check.fall(1.0, lambda: []) is None
    assert check.fall(1.0, lambda: []) is None
    assert check.fall(1.0, lambda: [2]) is None  # a foot down: the count starts again
    assert check.fall(1.0, lambda: []) is None
    assert check.fall(1.0, lambda: []) is None
    ending, detail = check.fall(1.0, lambda: [])
    assert ending is Ending.flight and "3 steps" in detail


def test_a_non_finite_or_impossibly_fast_body_is_unstable():
    check = EndCheck(None, 0.032, LINKS, FEET)
    gps = np.zeros((3, 3))
    assert check.unstable(0, gps) == ""
    gps[1, 0] = 0.99 * MAX_BODY_SPEED * 0.032
    assert check.unstable(0, gps) == ""
    gps[2, 0] = gps[1, 0] + 1.01 * MAX_BODY_SPEED * 0.032
    assert "in one control step" in check.unstable(1, gps)
    gps[2, 0] = np.nan
    assert check.unstable(1, gps) == "the body's position is not finite"
    assert check.unstable(0, gps, "the engine said so") == "the engine said so"


def test_the_walking_stop_rule_counts_flight_in_whole_control_steps():
    from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings

    fall = FallConfig(tilt_limit_deg=30.0, body_contact=False, max_flight_time=0.32)
    rule = EvaluationSettings(fitness=FitnessConfig(name=FitnessName.walking, fall=fall)).stop_rule
    assert rule == StopRule(tilt_limit_deg=30.0, body_contact=False, max_flight_steps=10)
    assert EvaluationSettings().stop_rule is None  # the paper's fitness never stops at a fall


# -- in both engines ----------------------------------------------------------------------------
@pytest.mark.slow  # real simulations in both engines
def test_the_reference_tripod_never_falls_its_walking_fitness_is_its_paper_fitness(evaluator):
    tripod = robot.mantis().reference_gait()
    paper, whole = evaluator.rollout(tripod)
    walking, walked = evaluator.rollout(tripod, fitness=WALKING)
    assert walked.ending is Ending.window and walked.end_step == evaluator.settings.window_steps
    assert np.float64(walking).tobytes() == np.float64(paper).tobytes()
    assert np.array_equal(walked.gps, whole.gps)


def falling_genome(evaluator: GaitEvaluator, random_genomes, ending: Ending) -> np.ndarray:
    """The first of the seeded random genomes that falls by ``ending`` under the walking rule."""
    for genome in random_genomes:
        if evaluator.rollout(genome, fitness=WALKING)[1].ending is ending:
            return genome
    raise AssertionError(f"none of the random genomes fell by {ending}")


@pytest.mark.slow  # real simulations in both engines
@pytest.mark.parametrize("ending", [Ending.tilt, Ending.contact])
def test_a_falling_gait_stops_at_its_fall_with_the_distance_and_trace_up_to_there(
    evaluator, random_genomes, ending
):
    genome = falling_genome(evaluator, random_genomes, ending)
    paper, whole = evaluator.rollout(genome, record=True)
    walking, fell = evaluator.rollout(genome, record=True, fitness=WALKING)
    end = fell.end_step
    assert fell.ending is ending and 0 < end < evaluator.settings.window_steps
    # the same simulation up to the fall, bit for bit, and nothing after it
    assert np.array_equal(fell.gps, whole.gps[: end + 1])
    assert walking == max_horizontal_distance(whole.gps[: end + 1])
    assert walking <= paper
    assert len(fell.traces.time) == end
    assert np.array_equal(fell.traces.base_orientation, whole.traces.base_orientation[:end])
    tilt = tilt_deg(whole.traces.base_orientation)
    limit = WALKING.fall.tilt_limit_deg
    # no step before the end was a fall by tilt; the step it ended at was (for a tilt)
    assert (tilt[: end - 1] <= limit).all()
    if ending is Ending.tilt:
        assert tilt[end - 1] > limit and f"(limit {limit:g})" in fell.detail
    else:
        link = fell.detail.removesuffix(" touched the ground").split(", ")
        assert link and not any(name.endswith("_foot") for name in link), fell.detail


def bang_bang(torque: float, steps: int = 40) -> MotorPlan:
    """Every joint thrown from one end of its range to the other each control step."""
    targets = np.tile(robot.mantis().standing_pose.reshape(-1), (steps, 1))
    targets[0::2] = np.tile(robot.JOINT_LOWER, robot.mantis().legs)
    targets[1::2] = np.tile(robot.JOINT_UPPER, robot.mantis().legs)
    return MotorPlan(targets, np.full(robot.mantis().n_joints, torque), 2)


# What makes each engine blow up: PyBullet's motors with an absurd gain and no velocity cap
# (its own velocity cap otherwise holds every joint to 10 rad/s); MuJoCo with an infinite torque,
# which it answers with its own instability warning (it resets its state and would carry on).
ABSURD = {
    "pybullet": (dict(motor_gain=1e4, max_velocity=1e9), 1e12, "in one control step"),
    "mujoco": ({}, np.inf, "MuJoCo reported an unstable simulation (mjWARN_BADQACC"),
}


@pytest.fixture(params=sorted(ABSURD))
def blown_evaluator(request, monkeypatch):
    """An evaluator of each engine whose every plan is absurd (and the message it should give)."""
    from hexapod_ga.config.settings import SimConfig
    from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings

    sim_changes, torque, said = ABSURD[request.param]
    sim = dataclasses.replace(SimConfig(engine=request.param, window=1.28), **sim_changes)
    evaluator = GaitEvaluator(EvaluationSettings(sim=sim))
    monkeypatch.setattr(evaluator, "plan", lambda genome: bang_bang(torque))
    yield evaluator, said
    evaluator.close()


@pytest.mark.slow  # real simulations in both engines
@pytest.mark.sim
def test_each_engine_reports_a_blow_up_and_the_evaluation_is_failed_not_scored(blown_evaluator):
    evaluator, said = blown_evaluator
    result = evaluator.evaluate(robot.mantis().reference_gait())
    assert result.ending is Ending.unstable and said in result.detail
    assert result.fitness == FAILED_FITNESS
    assert 1 <= result.end_step < 38
    # the same under the walking fitness: a blow-up is never taken for a fall
    fitness, rollout = evaluator.rollout(robot.mantis().reference_gait(), fitness=WALKING)
    assert rollout.ending is Ending.unstable and fitness == FAILED_FITNESS


@pytest.mark.slow  # a real smoke run
@pytest.mark.sim
def test_a_run_logs_and_marks_every_evaluation_that_blew_up(tmp_path, monkeypatch, caplog):
    from hexapod_ga.evaluate import gait_evaluator
    from hexapod_ga.evolve import loop
    from hexapod_ga.evolve.compose import compose_config, to_run_config

    overrides = ["sim.engine=mujoco", "scale=smoke", "strategy=centralized", "budget=50"]
    cfg, resolved = to_run_config(compose_config([*overrides, "progress=false"]))
    plan = gait_evaluator.GaitEvaluator.plan

    def absurd_for_some(self, genome):  # an infinite torque for the gaits of larger RP amplitude
        if genome[0, 0, robot.AMPLITUDE] > 0.25:
            return bang_bang(np.inf, self.settings.window_steps + self.settings.sim.settle_steps)
        return plan(self, genome)

    monkeypatch.setattr(gait_evaluator.GaitEvaluator, "plan", absurd_for_some)
    with caplog.at_level(logging.WARNING, logger="hexapod_ga"):
        loop.run(cfg, tmp_path, resolved)
    table = pd.read_parquet(tmp_path / layout.EVALUATIONS)
    blown = table["RP_coxa_A"] > 0.25
    assert 0 < blown.sum() < len(table)
    assert (table.loc[blown, "ended"] == "unstable").all()
    assert (table.loc[blown, "fitness"] == FAILED_FITNESS).all()
    assert (table.loc[~blown, "ended"] != "unstable").all()
    lines = [r.getMessage() for r in caplog.records if "blew up" in r.getMessage()]
    assert len(lines) == blown.sum()
    first = int(table.loc[blown, "evaluation"].iloc[0])
    assert any(line.startswith(f"{tmp_path}: evaluation {first} blew up") for line in lines)
    generations = pd.read_parquet(tmp_path / layout.GENERATIONS)
    assert generations["unstable"].sum() == blown.sum()


def test_up_axis_of_the_identity_is_vertical_and_of_a_quarter_turn_horizontal():
    assert up_axis_z([0, 0, 0, 1]) == 1.0
    half = np.sqrt(0.5)
    assert abs(up_axis_z([half, 0, 0, half])) < 1e-12


def test_every_ending_has_its_own_journal_code_and_reads_back_from_it():
    codes = [ending.code for ending in Ending]
    assert len(set(codes)) == len(codes) == len(Ending)
    assert all(isinstance(code, int) and 0 <= code < 128 for code in codes)  # the journal's int8
    assert all(Ending.from_code(ending.code) is ending for ending in Ending)
