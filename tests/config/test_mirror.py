"""The mirror image of a gait (``hexapod_ga.config.mirror``): its legs, its genes, an involution."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga.config import robot
from hexapod_ga.config.mirror import MIRROR_SIGN, mirror_genome, mirror_leg, mirror_legs
from hexapod_ga.config.settings import InitConfig
from hexapod_ga.evolve.operators import random_chromosomes, repair

COXA, FEMUR, TIBIA = range(3)


def gaits(legs: int, n: int = 50) -> np.ndarray:
    """The reference gait and ``n`` random gaits, (n + 1, N, 3, 3)."""
    mantis = robot.mantis(legs)
    drawn = random_chromosomes((n, legs), InitConfig(), np.random.default_rng(legs))
    return np.concatenate([mantis.reference_gait()[None], drawn])


@pytest.mark.parametrize(
    ("legs", "mirrors"),
    [(4, (2, 3, 0, 1)), (6, (3, 4, 5, 0, 1, 2)), (8, (4, 5, 6, 7, 0, 1, 2, 3))],
)
def test_each_leg_mirrors_the_leg_mounted_across_the_body(legs, mirrors):
    mantis = robot.mantis(legs)
    assert mirror_legs(mantis) == mirrors
    for leg, other in enumerate(mirrors):
        assert (
            mantis.leg_names[other]
            == {"R": "L", "L": "R"}[mantis.leg_names[leg][0]] + (mantis.leg_names[leg][1:])
        )
        assert np.array_equal(mantis.coxa_mounts[other], mantis.coxa_mounts[leg] * [1, -1, 1])
        assert mirror_leg(mantis, mirror_leg(mantis, leg)) == leg


def test_no_leg_disabled_mirrors_to_none_and_a_leg_out_of_range_is_refused():
    mantis = robot.mantis()
    assert mirror_leg(mantis, None) is None
    with pytest.raises(ValueError, match="leg=6 is not a leg; allowed: none or 0-5"):
        mirror_leg(mantis, 6)


def test_the_coxa_range_is_symmetric_so_a_negated_coxa_offset_stays_in_it():
    negated = MIRROR_SIGN < 0
    assert negated.tolist() == [True, False, False]  # the coxa only
    np.testing.assert_array_equal(robot.JOINT_LOWER[negated], -robot.JOINT_UPPER[negated])


@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
def test_the_mirror_gives_leg_k_genes_to_its_mirror_with_the_coxa_negated(legs):
    genome = gaits(legs)
    mirrored = mirror_genome(genome)
    for leg, other in enumerate(mirror_legs(robot.mantis(legs))):
        own, image = genome[:, leg], mirrored[:, other]
        np.testing.assert_array_equal(image[:, (FEMUR, TIBIA)], own[:, (FEMUR, TIBIA)])
        np.testing.assert_array_equal(
            image[:, COXA, robot.AMPLITUDE], own[:, COXA, robot.AMPLITUDE]
        )
        np.testing.assert_array_equal(image[:, COXA, robot.OFFSET], -own[:, COXA, robot.OFFSET])
        shift = np.mod(image[:, COXA, robot.PHASE] - own[:, COXA, robot.PHASE], robot.TWO_PI)
        np.testing.assert_allclose(shift, np.pi, atol=1e-15)
    # a valid gait's mirror is valid: phases in [0, 2 pi), offsets inside the joints' ranges
    np.testing.assert_array_equal(repair(mirrored), mirrored)


@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
def test_mirroring_twice_gives_the_gait_back(legs):
    genome = gaits(legs, n=500)
    twice = mirror_genome(mirror_genome(genome))
    phase = robot.PHASE
    others = [p for p in range(robot.N_PARAMS) if p != phase]
    np.testing.assert_array_equal(twice[..., others], genome[..., others])
    # (phi + pi) + pi, each wrapped, rounds: to within a few units of the last place of 2 pi
    difference = np.abs(twice[..., phase] - genome[..., phase])
    assert np.minimum(difference, robot.TWO_PI - difference).max() <= 2e-15


def test_the_tripods_mirror_is_the_tripod_half_a_cycle_later():
    # the mirror swaps the tripods {RP, RA, LM} and {RM, LP, LA}, which move half a cycle apart
    tripod = robot.mantis().reference_gait()
    later = tripod.copy()
    later[..., robot.PHASE] = robot.wrap_phase(later[..., robot.PHASE] + np.pi)
    np.testing.assert_allclose(mirror_genome(tripod), later, rtol=0, atol=1e-15)


def test_a_genome_of_no_mantis_is_refused():
    with pytest.raises(ValueError, match="robot.legs=5 is not allowed"):
        mirror_genome(np.zeros((5, 3, 3)))
    with pytest.raises(ValueError, match=r"expected \(\.\.\., N legs, 3, 3\)"):
        mirror_genome(np.zeros((6, 3, 2)))
