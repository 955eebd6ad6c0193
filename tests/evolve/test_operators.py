"""Tests of the GA operators: repair, initialisation, roulette, crossover, mutation, generation."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga.config.robot import AMPLITUDE, JOINT_LOWER, JOINT_UPPER, OFFSET, PHASE, TWO_PI
from hexapod_ga.config.settings import GAConfig, InitConfig, MutationConfig, MutationKind
from hexapod_ga.evolve.operators import (
    elite_count,
    mutate,
    mutate_per_joint,
    mutate_single_point,
    next_generation,
    random_chromosomes,
    rank,
    repair,
    roulette,
    uniform_crossover,
)

SIZE = 0.05


def interior_chromosomes(shape_prefix: tuple[int, ...], rng: np.random.Generator) -> np.ndarray:
    """Valid chromosomes at least 2 * SIZE away from every clip, so no perturbation is clipped."""
    chromosomes = np.empty((*shape_prefix, 3, 3))
    joints = (*shape_prefix, 3)
    chromosomes[..., AMPLITUDE] = rng.uniform(2 * SIZE, 0.5, size=joints)
    chromosomes[..., PHASE] = rng.uniform(0.0, TWO_PI, size=joints)
    chromosomes[..., OFFSET] = rng.uniform(JOINT_LOWER + 2 * SIZE, JOINT_UPPER - 2 * SIZE, joints)
    return chromosomes


def circular_change(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    """after - before, with phase differences taken on the circle, in (-pi, pi]."""
    change = after - before
    change[..., PHASE] = -np.mod(-change[..., PHASE] + np.pi, TWO_PI) + np.pi
    return change


# --- repair ----------------------------------------------------------------------------------


def test_repair_wraps_phases_into_zero_two_pi():
    chromosomes = np.zeros((7, 3, 3))
    phases = np.array([-1e-20, -0.5, TWO_PI, 3 * TWO_PI + 0.25, -7 * TWO_PI + 1.0, 1.0, 6.0])
    chromosomes[:, :, PHASE] = phases[:, None]
    chromosomes[:, :, OFFSET] = -0.5  # inside every joint's range
    repaired = repair(chromosomes)[:, 0, PHASE]
    assert np.all(repaired >= 0.0)
    assert np.all(repaired < TWO_PI)
    np.testing.assert_allclose(repaired, [0.0, TWO_PI - 0.5, 0.0, 0.25, 1.0, 1.0, 6.0], atol=1e-12)


def test_repair_clips_amplitude_at_zero_and_offsets_into_each_joint_range():
    rng = np.random.default_rng(0)
    chromosomes = rng.uniform(-5.0, 5.0, size=(1000, 3, 3))
    repaired = repair(chromosomes)
    assert np.all(repaired[..., AMPLITUDE] >= 0.0)
    assert np.all(repaired[..., OFFSET] >= JOINT_LOWER)
    assert np.all(repaired[..., OFFSET] <= JOINT_UPPER)
    # Clipping, not rescaling: in-range values are untouched, out-of-range ones sit on the limit.
    inside = (chromosomes[..., OFFSET] >= JOINT_LOWER) & (chromosomes[..., OFFSET] <= JOINT_UPPER)
    assert np.array_equal(repaired[..., OFFSET][inside], chromosomes[..., OFFSET][inside])
    below = chromosomes[..., OFFSET] < JOINT_LOWER
    assert np.array_equal(
        repaired[..., OFFSET][below], np.broadcast_to(JOINT_LOWER, below.shape)[below]
    )
    positive = chromosomes[..., AMPLITUDE] > 0
    assert np.array_equal(repaired[..., AMPLITUDE][positive], chromosomes[..., AMPLITUDE][positive])
    assert np.all(repaired[..., AMPLITUDE][~positive] == 0.0)


def test_repair_is_pure():
    chromosomes = np.full((2, 3, 3), -10.0)
    before = chromosomes.copy()
    repair(chromosomes)
    assert np.array_equal(chromosomes, before)


def test_repair_rejects_wrong_shape_and_non_finite():
    with pytest.raises(ValueError, match="shape"):
        repair(np.zeros((5, 9)))
    bad = np.zeros((3, 3))
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        repair(bad)


# --- random_chromosomes ----------------------------------------------------------------------


def test_random_chromosomes_shape_and_ranges():
    init = InitConfig()
    chromosomes = random_chromosomes((6, 500), init, np.random.default_rng(1))
    assert chromosomes.shape == (6, 500, 3, 3)
    amplitude = chromosomes[..., AMPLITUDE]
    assert amplitude.min() >= 0.0 and amplitude.max() <= 0.5
    assert amplitude.mean() == pytest.approx(0.25, abs=0.01)
    phase = chromosomes[..., PHASE]
    assert phase.min() >= 0.0 and phase.max() < TWO_PI
    assert phase.mean() == pytest.approx(np.pi, abs=0.05)
    offset = chromosomes[..., OFFSET]
    assert np.all(offset >= np.maximum(JOINT_LOWER, -0.5))
    assert np.all(offset <= np.minimum(JOINT_UPPER, 0.5))
    # The tibia range (-120..-20 deg) cuts U(-0.5, 0.5): most tibia offsets sit on -20 deg.
    tibia_on_limit = np.mean(offset[..., 2] == JOINT_UPPER[2])
    assert tibia_on_limit == pytest.approx((0.5 - JOINT_UPPER[2]) / 1.0, abs=0.02)
    # Coxa (+-90 deg) does not cut U(-0.5, 0.5): the coxa offsets spread over it.
    assert offset[..., 0].min() < -0.49 and offset[..., 0].max() > 0.49


def test_random_chromosomes_accepts_an_int_prefix_and_follows_the_generator():
    init = InitConfig()
    a = random_chromosomes(4, init, np.random.default_rng(3))
    b = random_chromosomes(4, init, np.random.default_rng(3))
    c = random_chromosomes(4, init, np.random.default_rng(4))
    assert a.shape == (4, 3, 3)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


# --- roulette --------------------------------------------------------------------------------


def test_roulette_picks_in_proportion_to_fitness():
    fitness = np.array([1.0, 0.0, 3.0, 0.5, 5.5])
    picks = roulette(fitness, 200_000, np.random.default_rng(5))
    assert picks.shape == (200_000,)
    frequency = np.bincount(picks, minlength=len(fitness)) / len(picks)
    np.testing.assert_allclose(frequency, fitness / fitness.sum(), atol=0.005)
    assert frequency[1] == 0.0  # zero fitness is never drawn


def test_roulette_is_uniform_when_all_fitness_is_zero():
    picks = roulette(np.zeros(4), 200_000, np.random.default_rng(6))
    frequency = np.bincount(picks, minlength=4) / len(picks)
    np.testing.assert_allclose(frequency, 0.25, atol=0.005)


def test_roulette_handles_huge_fitness_without_overflow():
    picks = roulette(np.array([1e308, 1e308, 0.0]), 10_000, np.random.default_rng(7))
    assert set(np.unique(picks)) == {0, 1}


@pytest.mark.parametrize(
    ("bad", "message"),
    [(-1.0, "non-negative"), (np.nan, "finite"), (np.inf, "finite")],
)
def test_roulette_rejects_negative_or_non_finite_fitness(bad, message):
    with pytest.raises(ValueError, match=message):
        roulette(np.array([1.0, bad, 2.0]), 3, np.random.default_rng(0))


def test_roulette_rejects_empty_fitness():
    with pytest.raises(ValueError, match="non-empty"):
        roulette(np.array([]), 1, np.random.default_rng(0))


# --- uniform crossover -----------------------------------------------------------------------


def test_uniform_crossover_takes_each_joint_triple_whole_from_one_parent():
    rng = np.random.default_rng(8)
    parent_a = rng.uniform(0, 1, size=(20_000, 3, 3))
    parent_b = rng.uniform(2, 3, size=(20_000, 3, 3))  # disjoint values: origin is unambiguous
    child = uniform_crossover(parent_a, parent_b, rng)
    assert child.shape == parent_a.shape
    joint_from_a = np.all(child == parent_a, axis=-1)
    joint_from_b = np.all(child == parent_b, axis=-1)
    assert np.all(joint_from_a ^ joint_from_b)  # every triple is whole, from exactly one parent
    assert joint_from_a.mean() == pytest.approx(0.5, abs=0.01)
    # Joints are drawn independently: all 8 patterns of a leg appear about equally often.
    pattern = joint_from_a @ np.array([1, 2, 4])
    np.testing.assert_allclose(np.bincount(pattern, minlength=8) / len(pattern), 1 / 8, atol=0.01)


def test_uniform_crossover_rejects_mismatched_parents():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="same shape"):
        uniform_crossover(np.zeros((2, 3, 3)), np.zeros((3, 3, 3)), rng)


# --- mutation --------------------------------------------------------------------------------


def test_single_point_mutation_changes_exactly_one_number_per_leg_chromosome():
    rng = np.random.default_rng(9)
    before = interior_chromosomes((5000, 6), rng)
    after = mutate_single_point(before, 1.0, SIZE, rng)
    change = circular_change(before, after)
    changed = change.reshape(5000, 6, 9) != 0
    assert np.all(changed.sum(axis=-1) == 1)
    deltas = change[change != 0]
    assert np.all(np.abs(deltas) <= SIZE + 1e-12)
    # U(-size, size): mean ~0, spread to the edges, variance size^2 / 3.
    assert deltas.mean() == pytest.approx(0.0, abs=0.002)
    assert np.abs(deltas).max() > 0.99 * SIZE
    assert deltas.var() == pytest.approx(SIZE**2 / 3, rel=0.05)
    # The mutated number is uniform over the 9.
    position = np.argmax(changed, axis=-1).reshape(-1)
    np.testing.assert_allclose(np.bincount(position, minlength=9) / position.size, 1 / 9, atol=0.01)


def test_single_point_mutation_stays_valid_and_within_size_at_the_limits():
    rng = np.random.default_rng(10)
    before = np.zeros((5000, 3, 3))
    before[..., AMPLITUDE] = 0.0  # on the clip
    before[..., PHASE] = rng.choice([0.0, TWO_PI - 1e-3], size=(5000, 3))  # next to the wrap
    before[..., OFFSET] = np.where(rng.random((5000, 3)) < 0.5, JOINT_LOWER, JOINT_UPPER)
    after = mutate_single_point(before, 1.0, SIZE, rng)
    assert np.all(after[..., AMPLITUDE] >= 0)
    assert np.all((after[..., PHASE] >= 0) & (after[..., PHASE] < TWO_PI))
    assert np.all((after[..., OFFSET] >= JOINT_LOWER) & (after[..., OFFSET] <= JOINT_UPPER))
    change = circular_change(before, after).reshape(5000, 9)
    assert np.all(np.abs(change) <= SIZE + 1e-12)
    assert np.all(np.count_nonzero(change, axis=-1) <= 1)
    # Some phases did wrap across 0 / 2 pi (a raw jump of almost 2 pi), in both directions.
    raw_phase_change = (after - before)[..., PHASE]
    assert np.any(raw_phase_change > np.pi) and np.any(raw_phase_change < -np.pi)


@pytest.mark.parametrize("probability", [0.0, 0.3])
def test_single_point_mutation_probability_is_per_leg_chromosome(probability):
    rng = np.random.default_rng(11)
    before = interior_chromosomes((50_000,), rng)
    after = mutate_single_point(before, probability, SIZE, rng)
    mutated = np.any(after != before, axis=(-2, -1))
    assert mutated.mean() == pytest.approx(probability, abs=0.01)
    assert np.all(np.count_nonzero(circular_change(before, after).reshape(-1, 9), axis=-1) <= 1)


def test_per_joint_mutation_statistics():
    rng = np.random.default_rng(12)
    before = interior_chromosomes((20_000,), rng)
    after = mutate_per_joint(before, 0.1, SIZE, rng)
    change = circular_change(before, after)
    joint_changed = np.any(change != 0, axis=-1)  # (n, 3)
    assert joint_changed.mean() == pytest.approx(0.1, abs=0.005)
    # A mutated joint has all of A, phi and O perturbed, each within +-size, independently.
    assert np.all(change[joint_changed] != 0)
    assert np.all(np.abs(change) <= SIZE + 1e-12)
    deltas = change[joint_changed]  # (m, 3)
    assert deltas.var(axis=0) == pytest.approx(np.full(3, SIZE**2 / 3), rel=0.1)
    assert abs(np.corrcoef(deltas[:, 0], deltas[:, 1])[0, 1]) < 0.05
    assert np.all(change[~joint_changed] == 0)


@pytest.mark.parametrize(
    ("kind", "function"),
    [
        (MutationKind.single_point, mutate_single_point),
        ("single_point", mutate_single_point),
        (MutationKind.per_joint, mutate_per_joint),
        ("per_joint", mutate_per_joint),
    ],
)
def test_mutate_dispatches_on_kind(kind, function):
    chromosomes = interior_chromosomes((50, 6), np.random.default_rng(13))
    cfg = MutationConfig(kind=kind, probability=0.7, size=0.2)
    expected = function(chromosomes, 0.7, 0.2, np.random.default_rng(14))
    assert np.array_equal(mutate(chromosomes, cfg, np.random.default_rng(14)), expected)


def test_mutate_rejects_an_unknown_kind():
    with pytest.raises(ValueError, match="allowed: single_point, per_joint"):
        mutate(np.zeros((3, 3)), MutationConfig(kind="gaussian"), np.random.default_rng(0))


# --- next_generation -------------------------------------------------------------------------


def test_next_generation_keeps_the_elites_unchanged_and_first_in_fitness_order():
    rng = np.random.default_rng(15)
    population = interior_chromosomes((50,), rng)  # off the clips, so every mutation shows
    fitness = rng.uniform(0, 1, 50)
    fitness[[3, 17, 40]] = 2.0  # a tie at the top: stable order 3, 17, 40
    result = next_generation(population, fitness, GAConfig(), rng)
    assert result.population.shape == population.shape
    assert elite_count(50, 0.5) == 25
    assert np.array_equal(result.elite_index[:3], [3, 17, 40])
    assert np.array_equal(result.elite_index, np.argsort(-fitness, kind="stable")[:25])
    assert np.array_equal(result.population[:25], population[result.elite_index])
    assert np.all(np.diff(result.elite_fitness) <= 0)
    # Children are new (single-point mutation with probability 1 changes every one).
    children = result.population[25:]
    assert not np.any(np.all(children[:, None] == population[None], axis=(-2, -1)))


def test_next_generation_with_elite_fraction_zero_keeps_none():
    rng = np.random.default_rng(16)
    population = interior_chromosomes((40,), rng)
    fitness = rng.uniform(0, 1, 40)
    result = next_generation(population, fitness, GAConfig(elite_fraction=0.0), rng)
    assert result.elite_index.size == 0 and result.elite_fitness.size == 0
    assert result.population.shape == population.shape
    # Not even the best survives unchanged: every individual is a mutated child.
    assert not np.any(np.all(result.population[:, None] == population[None], axis=(-2, -1)))


def test_next_generation_children_come_from_parents_with_fitness():
    rng = np.random.default_rng(17)
    population = random_chromosomes(30, InitConfig(), rng)
    fitness = np.zeros(30)
    fit = np.array([2, 11, 29])
    fitness[fit] = [1.0, 2.0, 3.0]
    ga = GAConfig(elite_fraction=0.0, mutation=MutationConfig(size=0.0))
    children = next_generation(population, fitness, ga, rng).population
    # Without mutation every joint triple of a child is that joint's triple of a fit individual.
    same_joint = np.all(children[:, None] == population[None, fit], axis=-1)  # (30, 3, 3)
    assert np.all(np.any(same_joint, axis=1))


def test_next_generation_applies_operators_per_leg_chromosome_of_whole_gaits():
    rng = np.random.default_rng(18)
    genome = interior_chromosomes((6,), rng)
    population = np.broadcast_to(genome, (40, 6, 3, 3)).copy()  # identical parents
    result = next_generation(population, np.ones(40), GAConfig(elite_fraction=0.25), rng)
    assert result.population.shape == (40, 6, 3, 3)
    children = result.population[10:]
    # Crossover of identical parents changes nothing, so each leg shows its single mutation.
    changed = circular_change(population[10:], children).reshape(30, 6, 9) != 0
    assert np.all(changed.sum(axis=-1) == 1)


def test_next_generation_rejects_a_fitness_of_the_wrong_length():
    population = np.zeros((10, 3, 3))
    with pytest.raises(ValueError, match=r"shape \(10,\)"):
        next_generation(population, np.ones(9), GAConfig(), np.random.default_rng(0))


def test_next_generation_is_reproducible_from_the_seed():
    population = random_chromosomes(20, InitConfig(), np.random.default_rng(19))
    fitness = np.linspace(0, 1, 20)
    a = next_generation(population, fitness, GAConfig(), np.random.default_rng(20)).population
    b = next_generation(population, fitness, GAConfig(), np.random.default_rng(20)).population
    c = next_generation(population, fitness, GAConfig(), np.random.default_rng(21)).population
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_rank_is_stable_descending():
    assert np.array_equal(rank(np.array([1.0, 3.0, 1.0, 3.0, 0.0])), [1, 3, 0, 2, 4])
    # Many ties (zero-distance gaits are common): equal fitness keeps population order.
    fitness = np.random.default_rng(22).integers(0, 5, 1000).astype(float)
    order = rank(fitness)
    assert np.all(np.diff(fitness[order]) <= 0)
    for value in range(5):
        tied = order[fitness[order] == value]
        assert np.all(np.diff(tied) > 0)
