"""Genetic operators on leg chromosomes: initialisation, repair, selection, crossover, mutation.

A leg chromosome is a float array of shape ``(3 joints, 3 parameters)`` (``robot.CHROMOSOME_SHAPE``)
holding, per joint (coxa, femur, tibia), the amplitude A (rad, >= 0), the phase phi (rad, in
[0, 2*pi)) and the offset O (rad, inside the joint's range) of its sinusoid. Every operator takes
arrays with any number of leading axes, ``(..., 3, 3)``: a single chromosome, a population of leg
chromosomes ``(n, 3, 3)``, or a population of whole gaits ``(n, 6, 3, 3)``. The operators always
act per leg chromosome, so the per-number rates of crossover and mutation are the same whichever
strategy calls them.

All functions are pure (they return new arrays and never modify their inputs) and vectorised (no
Python loop over individuals). Randomness comes only from the ``numpy.random.Generator`` passed in.

Sources of the choices (the paper, and the authors' public Webots code): roulette selection,
uniform crossover and single-point mutation are the paper's words; selection on raw fitness,
uniform when all are zero, the top half surviving unchanged, crossover per joint triple and the
per-joint mutation are the authors' code.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from hexapod_ga.config.robot import (
    AMPLITUDE,
    CHROMOSOME_SHAPE,
    JOINT_LOWER,
    JOINT_UPPER,
    N_JOINTS_PER_LEG,
    N_PARAMS,
    OFFSET,
    PHASE,
    wrap_phase,
)
from hexapod_ga.config.settings import GAConfig, InitConfig, MutationConfig, MutationKind

CHROMOSOME_SIZE = N_JOINTS_PER_LEG * N_PARAMS  # 9 numbers in one leg chromosome


def _as_chromosomes(array: np.ndarray, what: str = "chromosomes") -> np.ndarray:
    """``array`` as a float array, checked to end in the chromosome shape ``(3, 3)``."""
    array = np.asarray(array, dtype=float)
    if array.shape[-2:] != CHROMOSOME_SHAPE:
        raise ValueError(
            f"{what} must have shape (..., {CHROMOSOME_SHAPE[0]}, {CHROMOSOME_SHAPE[1]}) "
            f"(joints, parameters A/phi/O); got shape {array.shape}"
        )
    return array


def _check_probability(probability: float, what: str) -> None:
    if not 0.0 <= probability <= 1.0:
        raise ValueError(f"{what} must be in [0, 1]; got {probability}")


def _check_mutation(probability: float, size: float) -> None:
    _check_probability(probability, "mutation probability")
    if size < 0:
        raise ValueError(f"mutation size must be >= 0; got {size}")


def repair(chromosomes: np.ndarray) -> np.ndarray:
    """Moves chromosomes back into the valid parameter space.

    Amplitudes are clipped at 0, phases wrapped modulo 2*pi into [0, 2*pi), and the offset of
    joint j clipped into ``[robot.JOINT_LOWER[j], robot.JOINT_UPPER[j]]``.

    Args:
        chromosomes: ``(..., 3, 3)`` leg chromosomes (rad).

    Returns:
        A new ``(..., 3, 3)`` float array; the input is not modified.

    Raises:
        ValueError: if the shape does not end in ``(3, 3)`` or a number is not finite.
    """
    repaired = np.array(_as_chromosomes(chromosomes), dtype=float, copy=True)
    if not np.all(np.isfinite(repaired)):
        raise ValueError("chromosomes contain non-finite numbers (nan or inf)")
    repaired[..., AMPLITUDE] = np.maximum(repaired[..., AMPLITUDE], 0.0)
    repaired[..., PHASE] = wrap_phase(repaired[..., PHASE])
    repaired[..., OFFSET] = np.clip(repaired[..., OFFSET], JOINT_LOWER, JOINT_UPPER)
    return repaired


def random_chromosomes(
    shape_prefix: int | Sequence[int], init: InitConfig, rng: np.random.Generator
) -> np.ndarray:
    """Random leg chromosomes, the initial populations of every strategy.

    A ~ U(init.amplitude), phi ~ U(init.phase) and O ~ U(init.offset), independently for every
    joint, then :func:`repair`. With the default ranges (the authors' code) repair only clips
    offsets into each joint's range: the default tibia range (-120..-20 deg) lies almost wholly
    below U(-0.5, 0.5) rad, so most initial tibia offsets start at the -20 deg limit.

    The authors' code left the offset unclipped and clipped the commanded angle
    ``O + A sin(...)`` instead. For a zero amplitude the two are the same; for a non-zero
    amplitude an out-of-range offset there gave a command stuck at the limit, whereas here it
    gives an oscillation about the limit (the controller's own clipping then cuts the part beyond
    it). Clipping the offset keeps every genome inside the space the joints can reach, so the
    mutation steps act on numbers that matter.

    Args:
        shape_prefix: the leading shape, e.g. ``(6, 50)`` for six leg populations of 50, or an int.
        init: the sampling ranges (rad).
        rng: the random generator.

    Returns:
        ``(*shape_prefix, 3, 3)`` float array of valid chromosomes.
    """
    if isinstance(shape_prefix, int | np.integer):
        prefix: tuple[int, ...] = (int(shape_prefix),)
    else:
        prefix = tuple(int(size) for size in shape_prefix)
    chromosomes = np.empty((*prefix, *CHROMOSOME_SHAPE))
    for param, (low, high), what in (
        (AMPLITUDE, init.amplitude, "amplitude"),
        (PHASE, init.phase, "phase"),
        (OFFSET, init.offset, "offset"),
    ):
        if not low <= high:
            raise ValueError(f"init.{what} must be (low, high) with low <= high; got {low, high}")
        chromosomes[..., param] = rng.uniform(low, high, size=(*prefix, N_JOINTS_PER_LEG))
    return repair(chromosomes)


def roulette(fitness: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """Stochastic proportionate (roulette-wheel) selection on raw fitness, with replacement.

    Individual i is drawn with probability ``fitness[i] / fitness.sum()``; an individual of zero
    fitness is never drawn unless all fitnesses are zero, in which case the draw is uniform
    (the authors' code).

    Args:
        fitness: ``(n,)`` non-negative finite fitness values (m for the distance fitness), n >= 1.
        k: how many indices to draw.
        rng: the random generator.

    Returns:
        ``(k,)`` int array of indices into ``fitness``.

    Raises:
        ValueError: on an empty or non-1-D fitness, a negative or non-finite fitness, or k < 0.
    """
    fitness = np.asarray(fitness, dtype=float)
    if fitness.ndim != 1 or fitness.size == 0:
        raise ValueError(f"fitness must be a non-empty 1-D array; got shape {fitness.shape}")
    bad = ~np.isfinite(fitness)
    if np.any(bad):
        raise ValueError(
            "roulette selection needs finite fitness; non-finite values at indices "
            f"{np.flatnonzero(bad).tolist()}"
        )
    if np.any(fitness < 0):
        raise ValueError(
            "roulette selection needs non-negative fitness; negative values at indices "
            f"{np.flatnonzero(fitness < 0).tolist()} (min {fitness.min()})"
        )
    k = operator.index(k)
    if k < 0:
        raise ValueError(f"k must be >= 0; got {k}")
    top = fitness.max()
    # Dividing by the maximum first keeps the cumulative sum finite for huge fitness values.
    weights = np.ones_like(fitness) if top == 0 else fitness / top
    cdf = np.cumsum(weights)
    cdf /= cdf[-1]  # exactly 1.0 at the end, so every uniform draw in [0, 1) lands on a slot
    # side="right" skips the empty slots of zero-fitness individuals.
    return np.searchsorted(cdf, rng.random(k), side="right")


def uniform_crossover(
    parent_a: np.ndarray, parent_b: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """Uniform crossover per joint: each joint's (A, phi, O) triple comes whole from one parent.

    Args:
        parent_a: ``(..., 3, 3)`` chromosomes.
        parent_b: chromosomes of the same shape.
        rng: the random generator; one mask of shape ``(..., 3)`` is drawn, True (probability
            0.5) taking the joint from ``parent_a``.

    Returns:
        ``(..., 3, 3)`` children.
    """
    parent_a = _as_chromosomes(parent_a, "parent_a")
    parent_b = _as_chromosomes(parent_b, "parent_b")
    if parent_a.shape != parent_b.shape:
        raise ValueError(
            f"parents must have the same shape; got {parent_a.shape} and {parent_b.shape}"
        )
    from_a = rng.random(parent_a.shape[:-1]) < 0.5
    return np.where(from_a[..., None], parent_a, parent_b)


def mutate_single_point(
    chromosomes: np.ndarray, probability: float, size: float, rng: np.random.Generator
) -> np.ndarray:
    """The paper's single-point mutation, once per leg chromosome.

    With probability ``probability`` a leg chromosome gets exactly one of its 9 numbers, chosen
    uniformly, perturbed by U(-size, size); then :func:`repair` (so a perturbed phase wraps and a
    perturbed amplitude or offset may be clipped, which only shrinks the change).

    Args:
        chromosomes: ``(..., 3, 3)`` chromosomes.
        probability: chance that a leg chromosome is mutated, in [0, 1].
        size: half-width of the uniform perturbation (rad), >= 0.
        rng: the random generator (always draws the same amount for a given shape).

    Returns:
        ``(..., 3, 3)`` mutated and repaired chromosomes.
    """
    chromosomes = _as_chromosomes(chromosomes)
    _check_mutation(probability, size)
    prefix = chromosomes.shape[:-2]
    mutated = rng.random(prefix) < probability
    position = rng.integers(0, CHROMOSOME_SIZE, size=prefix)
    delta = rng.uniform(-size, size, size=prefix)
    flat = chromosomes.reshape(-1, CHROMOSOME_SIZE).copy()
    flat[np.arange(flat.shape[0]), position.reshape(-1)] += np.where(mutated, delta, 0.0).reshape(
        -1
    )
    return repair(flat.reshape(chromosomes.shape))


def mutate_per_joint(
    chromosomes: np.ndarray, probability: float, size: float, rng: np.random.Generator
) -> np.ndarray:
    """The authors' mutation: each joint w.p. ``probability`` gets U(-size, size) on A, phi and O.

    The three perturbations of a joint are independent draws. Then :func:`repair`.

    Args:
        chromosomes: ``(..., 3, 3)`` chromosomes.
        probability: chance that a joint is mutated, in [0, 1] (the authors used 0.1).
        size: half-width of the uniform perturbation (rad), >= 0.
        rng: the random generator (always draws the same amount for a given shape).

    Returns:
        ``(..., 3, 3)`` mutated and repaired chromosomes.
    """
    chromosomes = _as_chromosomes(chromosomes)
    _check_mutation(probability, size)
    mutated = rng.random(chromosomes.shape[:-1]) < probability
    delta = rng.uniform(-size, size, size=chromosomes.shape)
    return repair(chromosomes + np.where(mutated[..., None], delta, 0.0))


_MUTATIONS = {
    MutationKind.single_point: mutate_single_point,
    MutationKind.per_joint: mutate_per_joint,
}


def mutate(chromosomes: np.ndarray, cfg: MutationConfig, rng: np.random.Generator) -> np.ndarray:
    """Applies the mutation named by ``cfg.kind`` with ``cfg.probability`` and ``cfg.size``.

    Args:
        chromosomes: ``(..., 3, 3)`` chromosomes.
        cfg: the mutation settings; ``kind`` may be a :class:`MutationKind` or its string value.
        rng: the random generator.

    Returns:
        ``(..., 3, 3)`` mutated and repaired chromosomes.
    """
    try:
        kind = MutationKind(cfg.kind)
    except ValueError:
        allowed = ", ".join(kind.value for kind in MutationKind)
        raise ValueError(f"unknown mutation kind {cfg.kind!r}; allowed: {allowed}") from None
    return _MUTATIONS[kind](chromosomes, cfg.probability, cfg.size, rng)


def elite_count(n: int, elite_fraction: float) -> int:
    """Number of individuals kept unchanged: ``round(elite_fraction * n)`` (half to even)."""
    _check_probability(elite_fraction, "elite_fraction")
    return round(elite_fraction * n)


def rank(fitness: np.ndarray) -> np.ndarray:
    """Indices sorting ``fitness`` (n,) from best to worst; ties keep their order (stable)."""
    return np.argsort(-np.asarray(fitness, dtype=float), kind="stable")


class NextGeneration(NamedTuple):
    """What :func:`next_generation` returns."""

    population: np.ndarray
    """``(n, ..., 3, 3)``: the elites, best first, then the children."""
    elite_index: np.ndarray
    """``(n_elite,)`` indices of the elites in the old population, best first."""
    elite_fitness: np.ndarray
    """``(n_elite,)`` the elites' fitness, descending."""


def next_generation(
    population: np.ndarray, fitness: np.ndarray, ga: GAConfig, rng: np.random.Generator
) -> NextGeneration:
    """One generation of the GA: elitism, roulette selection, uniform crossover, mutation.

    The population is ranked by fitness (descending, stable). The top
    ``round(ga.elite_fraction * n)`` survive unchanged, first and in fitness order (the authors'
    code keeps the top half). Every other place is filled by a child of two parents drawn by
    :func:`roulette` from the whole population, combined by :func:`uniform_crossover` and passed
    through :func:`mutate`. ``elite_fraction = 0`` gives a pure roulette GA. All operators act per
    leg chromosome, so a whole-gait population gets one crossover mask entry per joint and one
    single-point mutation per leg.

    Args:
        population: ``(n, ..., 3, 3)``: n individuals, each a leg chromosome ``(3, 3)`` or any
            stack of them, e.g. a whole gait ``(6, 3, 3)``.
        fitness: ``(n,)`` non-negative finite fitness of each individual.
        ga: the GA settings (elite fraction and mutation are used here).
        rng: the random generator.

    Returns:
        A :class:`NextGeneration`; its ``population`` has the same shape as the input.

    Raises:
        ValueError: on mismatched shapes or a negative or non-finite fitness.
    """
    population = _as_chromosomes(population, "population")
    if population.ndim < 3:
        raise ValueError(
            f"population must have shape (n, ..., 3, 3) with n individuals; got {population.shape}"
        )
    fitness = np.asarray(fitness, dtype=float)
    n = population.shape[0]
    if fitness.shape != (n,):
        raise ValueError(f"fitness must have shape ({n},) for {n} individuals; got {fitness.shape}")
    n_elite = elite_count(n, ga.elite_fraction)
    n_children = n - n_elite
    # Selection first: roulette also validates the fitness, even when no child is needed.
    parents = roulette(fitness, 2 * n_children, rng).reshape(2, n_children)
    order = rank(fitness)
    elite_index = order[:n_elite]
    children = uniform_crossover(population[parents[0]], population[parents[1]], rng)
    children = mutate(children, ga.mutation, rng)
    return NextGeneration(
        population=np.concatenate([population[elite_index], children]),
        elite_index=elite_index,
        elite_fitness=fitness[elite_index],
    )
