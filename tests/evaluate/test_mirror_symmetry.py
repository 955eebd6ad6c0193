"""A gait with leg k disabled and its mirror image with the mirror of k disabled: the controller
commands mirror images, the URDF poses them as reflections, and PyBullet walks them alike within
the tolerance ``benchmarks/mirror_symmetry.py`` measures (docs/symmetry.md)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pybullet as p
import pytest

from hexapod_ga.config import robot
from hexapod_ga.config.mirror import MIRROR_SIGN, mirror_genome, mirror_leg, mirror_legs
from hexapod_ga.config.settings import AblateMode, ControllerConfig, InitConfig, SimConfig
from hexapod_ga.evaluate.controller import motor_plan
from hexapod_ga.evaluate.gait_evaluator import GaitEvaluator, evaluation_settings
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.evolve.operators import random_chromosomes
from hexapod_ga.sim.pybullet_sim import PyBulletSimulator

# The study scale's walking setting (4.16 s window, 8 ms physics step), the benchmark's "study"
SETTING = ["scale=study", "fitness=walking"]
# Bounds on the differences between a gait with leg k disabled and its mirror with the mirror of
# k disabled (k = none, 0-5; m): of the fitness, of the end x, and |y + y'| (the end y flips its
# sign). Their basis: `python benchmarks/mirror_symmetry.py --settings study` (docs/symmetry.md),
# whose pairs hold those of the gaits here, bit for bit. The reference tripod's largest over its
# 7 pairs were 0.0064, 0.0084 and 0.0127 m: bounds 1.5 times those. The random gaits' largest
# over 140 pairs (20 gaits) were 1.10, 1.48 and 0.81 m (a gait that falls where its mirror does
# not): bounds 1.5 times those; the medians over the 21 pairs of the three gaits here were 0.070,
# 0.062 and 0.041 m (the largest median of any three of the 20 gaits: 0.070, 0.062, 0.047).
TRIPOD_TOLERANCE = {"fitness": 0.01, "x": 0.013, "y": 0.02}
RANDOM_TOLERANCE = {"fitness": 1.65, "x": 2.2, "y": 1.2}
RANDOM_MEDIAN_TOLERANCE = {"fitness": 0.1, "x": 0.1, "y": 0.1}
RANDOM_GAITS = 3  # the benchmark's first three random gaits
COXA, FEMUR, TIBIA = range(robot.N_JOINTS_PER_LEG)


def benchmark_gaits() -> dict[str, np.ndarray]:
    """The tripod and the first random gaits of ``benchmarks/common.py: benchmark_gaits``."""
    drawn = random_chromosomes((20, robot.SIX_LEGS), InitConfig(), np.random.default_rng(2024))
    named = {"tripod": robot.mantis().reference_gait()}
    named |= {f"random-{i:02d}": genome for i, genome in enumerate(drawn[:RANDOM_GAITS])}
    return named


GAITS = benchmark_gaits()
CONDITIONS = (None, *range(robot.SIX_LEGS))


# -- the controller (unit tier) ------------------------------------------------------------------
@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
@pytest.mark.parametrize("mode", list(AblateMode))
def test_the_controller_commands_the_mirror_image_of_a_gaits_mirror(legs, mode):
    mantis = robot.mantis(legs)
    drawn = random_chromosomes((4, legs), InitConfig(), np.random.default_rng(legs))
    timing = {"controller": ControllerConfig(), "control_step": 0.032, "settle_steps": 10}
    legs_of_image = list(mirror_legs(mantis))
    for genome in [mantis.reference_gait(), *drawn]:
        for leg in (None, *range(legs)):
            own = motor_plan(genome, **timing, window_steps=130, ablate=leg, ablate_mode=mode)
            image = motor_plan(
                mirror_genome(genome),
                **timing,
                window_steps=130,
                ablate=mirror_leg(mantis, leg),
                ablate_mode=mode,
            )
            commands = own.targets.reshape(-1, legs, 3)[:, legs_of_image] * MIRROR_SIGN
            np.testing.assert_allclose(image.targets.reshape(-1, legs, 3), commands, atol=1e-12)
            torques = own.max_torque.reshape(legs, 3)[legs_of_image]
            np.testing.assert_array_equal(image.max_torque.reshape(legs, 3), torques)


# -- the URDF's kinematics -----------------------------------------------------------------------
def link_positions(sim: PyBulletSimulator, angles: np.ndarray) -> dict[str, np.ndarray]:
    """Every link's world position (m), by name, with the body at rest at (0, 0, 2) unturned."""
    cid = sim.client
    p.resetBasePositionAndOrientation(sim.robot, [0, 0, 2], [0, 0, 0, 1], physicsClientId=cid)
    sim.set_joint_angles(angles)
    links = list(range(len(sim.link_names)))
    states = p.getLinkStates(sim.robot, links, computeForwardKinematics=1, physicsClientId=cid)
    return {name: np.asarray(state[4]) for name, state in zip(sim.link_names, states, strict=True)}


@pytest.mark.sim
@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
def test_in_the_urdf_the_mirror_pose_is_the_reflection_of_the_pose(legs):
    mantis = robot.mantis(legs)
    angles = np.random.default_rng(legs).uniform(robot.JOINT_LOWER, robot.JOINT_UPPER, (legs, 3))
    legs_of_image = list(mirror_legs(mantis))
    names = dict(zip(mantis.leg_names, np.asarray(mantis.leg_names)[legs_of_image], strict=True))
    sim = PyBulletSimulator(SimConfig(settle_time=SimConfig.control_step), mantis)
    try:
        own = link_positions(sim, angles)
        image = link_positions(sim, angles[legs_of_image] * MIRROR_SIGN)
        coxa_kept = link_positions(sim, angles[legs_of_image])  # a wrong rule
    finally:
        sim.close()
    for link, position in own.items():
        leg, part = link.split("_", 1)
        mirrored = f"{names[leg]}_{part}"
        np.testing.assert_allclose(image[mirrored], position * [1, -1, 1], rtol=0, atol=1e-12)
    worst = max(
        np.abs(coxa_kept[f"{names[k]}_foot_link"] - own[f"{k}_foot_link"] * [1, -1, 1]).max()
        for k in names
    )
    assert worst > 0.5


# -- PyBullet's dynamics -------------------------------------------------------------------------
@pytest.fixture(scope="module")
def outcome():
    """``outcome(genome, leg)``: fitness and end (x, y) (m) of a gait with ``leg`` disabled at
    SETTING, each evaluated once."""
    cfg, _ = to_run_config(compose_config(SETTING))
    base = evaluation_settings(cfg)
    evaluators = {leg: GaitEvaluator(replace(base, ablate=leg)) for leg in CONDITIONS}
    done: dict[tuple[bytes, int | None], dict[str, float]] = {}

    def run(genome: np.ndarray, leg: int | None) -> dict[str, float]:
        if (genome.tobytes(), leg) not in done:
            fitness, rollout = evaluators[leg].rollout(genome)
            x, y = rollout.gps[-1, :2] - rollout.gps[0, :2]
            done[genome.tobytes(), leg] = {"fitness": fitness, "x": float(x), "y": float(y)}
        return done[genome.tobytes(), leg]

    yield run
    for evaluator in evaluators.values():
        evaluator.close()


def pairs(outcome, genome: np.ndarray, mirror=mirror_genome) -> list[tuple[dict, dict]]:
    """Per condition k: the gait with leg k disabled, its ``mirror`` with the mirror of k."""
    mantis = robot.mantis()
    return [
        (outcome(genome, leg), outcome(mirror(genome), mirror_leg(mantis, leg)))
        for leg in CONDITIONS
    ]


def differences(found: list[tuple[dict, dict]]) -> dict[str, np.ndarray]:
    """Per pair: the difference of fitness, of end x, and |y + y'| (the lateral displacement flips
    its sign), m."""
    return {
        "fitness": np.array([abs(own["fitness"] - image["fitness"]) for own, image in found]),
        "x": np.array([abs(own["x"] - image["x"]) for own, image in found]),
        "y": np.array([abs(own["y"] + image["y"]) for own, image in found]),
    }


def random_pairs(outcome, mirror=mirror_genome) -> list[tuple[dict, dict]]:
    return [
        pair for name in GAITS if name != "tripod" for pair in pairs(outcome, GAITS[name], mirror)
    ]


@pytest.mark.sim
@pytest.mark.slow
def test_the_tripod_with_leg_k_disabled_walks_as_its_mirror_with_the_mirror_of_k(outcome):
    found = pairs(outcome, GAITS["tripod"])
    for key, values in differences(found).items():
        assert values.max() <= TRIPOD_TOLERANCE[key], (key, values)
    for own, image in found:  # it drifts sideways, its mirror the other way
        assert own["y"] * image["y"] < 0 and abs(own["y"]) > TRIPOD_TOLERANCE["y"]


@pytest.mark.sim
@pytest.mark.slow
def test_random_gaits_with_leg_k_disabled_walk_as_their_mirrors_with_the_mirror_of_k(outcome):
    for key, values in differences(random_pairs(outcome)).items():
        assert values.max() <= RANDOM_TOLERANCE[key], (key, values)
        assert np.median(values) <= RANDOM_MEDIAN_TOLERANCE[key], (key, values)


def wrong_rule(genome: np.ndarray, rule: str) -> np.ndarray:
    """The mirror with one of its rules broken."""
    wrong = mirror_genome(genome)
    joints = [COXA] if rule in ("coxa offset kept", "coxa phase kept") else [FEMUR, TIBIA]
    if rule in ("coxa offset kept", "femur and tibia negated too"):
        wrong[:, joints, robot.OFFSET] *= -1
    if rule in ("coxa phase kept", "femur and tibia negated too"):
        wrong[:, joints, robot.PHASE] = robot.wrap_phase(wrong[:, joints, robot.PHASE] + np.pi)
    if rule == "legs not swapped":
        wrong = wrong[list(mirror_legs(robot.mantis()))]
    return wrong


@pytest.mark.sim
@pytest.mark.slow
@pytest.mark.parametrize(
    "rule",
    ["coxa offset kept", "coxa phase kept", "femur and tibia negated too", "legs not swapped"],
)
def test_a_wrong_mirror_rule_breaks_the_tripods_bounds_tenfold(rule, outcome):
    found = pairs(outcome, GAITS["tripod"], lambda genome: wrong_rule(genome, rule))
    excess = max(v.max() / TRIPOD_TOLERANCE[key] for key, v in differences(found).items())
    assert excess > 10


@pytest.mark.sim
@pytest.mark.slow
def test_keeping_the_coxa_offset_breaks_the_random_gaits_median_bounds(outcome):
    found = random_pairs(outcome, lambda genome: wrong_rule(genome, "coxa offset kept"))
    for key, values in differences(found).items():  # measured: 0.63, 1.31 and 0.53 m
        assert np.median(values) > 3 * RANDOM_MEDIAN_TOLERANCE[key], (key, values)
