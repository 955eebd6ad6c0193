"""Tests of the strategies' ask/tell behaviour, leg ablation, state/restore, and that they evolve.

No simulator: the fitness is a cheap stand-in, a Gaussian bump around a hidden target genome.
"""

from __future__ import annotations

import copy
import pickle
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

from hexapod_ga.config.robot import PHASE, mantis
from hexapod_ga.config.settings import GAConfig, InitConfig, StrategyConfig
from hexapod_ga.evolve.operators import random_chromosomes
from hexapod_ga.evolve.strategies import (
    STRATEGIES,
    Batch,
    Strategy,
    make_strategy,
    register_strategy,
)
from hexapod_ga.evolve.strategies.centralized import CentralizedConfig, CentralizedGA
from hexapod_ga.evolve.strategies.coev import CoevConfig, Collaborators, CooperativeCoevolution
from hexapod_ga.evolve.strategies.decentralized import DecentralizedConfig, DecentralizedGA, Pairing

CONFIGS = {
    "decentralized-shuffle": DecentralizedConfig(pairing=Pairing.shuffle),
    "decentralized-rank": DecentralizedConfig(pairing=Pairing.rank),
    "coev-previous": CoevConfig(collaborators=Collaborators.previous),
    "coev-current": CoevConfig(collaborators=Collaborators.current),
    "centralized": CentralizedConfig(),
}
all_configs = pytest.mark.parametrize("config", list(CONFIGS.values()), ids=list(CONFIGS))


def hidden_target(seed: int = 1000) -> np.ndarray:
    """A random valid genome (6, 3, 3) for the stand-in fitness to peak at."""
    return random_chromosomes(6, InitConfig(), np.random.default_rng(seed))


def stand_in_fitness(genomes: np.ndarray, target: np.ndarray, legs, scale: float = 10.0):
    """exp(-||genome - target||^2 / scale) over the given legs, phases compared on the circle."""
    legs = list(legs)
    difference = np.array(genomes)[:, legs] - target[legs]
    difference[..., PHASE] = np.mod(difference[..., PHASE] + np.pi, 2 * np.pi) - np.pi
    return np.exp(-np.sum(difference**2, axis=(1, 2, 3)) / scale)


def run(strategy: Strategy, n_tells: int, target: np.ndarray | None = None) -> list[Batch]:
    """Asks and tells ``n_tells`` times with the stand-in fitness; returns the batches asked."""
    target = hidden_target() if target is None else target
    batches = []
    for _ in range(n_tells):
        batch = strategy.ask()
        batches.append(batch)
        strategy.tell(stand_in_fitness(batch.genomes, target, strategy.active_legs))
    return batches


def build(config, ablate=None, seed=0, **ga) -> Strategy:
    return make_strategy(config, GAConfig(**ga), ablate, np.random.default_rng(seed))


def tells_per_generation(strategy: Strategy) -> int:
    if isinstance(strategy, CooperativeCoevolution) and (
        strategy.collaborator_mode is Collaborators.current
    ):
        return len(strategy.active_legs)
    return 1


# --- registry --------------------------------------------------------------------------------


def test_registry_builds_each_strategy_from_its_config():
    assert {"decentralized", "coev", "centralized"} <= set(STRATEGIES)
    expected = {
        "decentralized-shuffle": DecentralizedGA,
        "decentralized-rank": DecentralizedGA,
        "coev-previous": CooperativeCoevolution,
        "coev-current": CooperativeCoevolution,
        "centralized": CentralizedGA,
    }
    for key, config in CONFIGS.items():
        assert type(build(config)) is expected[key]


def test_make_strategy_rejects_an_unknown_name_and_a_wrong_config():
    with pytest.raises(
        ValueError, match="unknown strategy 'nope'; known: decentralized, coev, centralized"
    ):
        make_strategy(StrategyConfig(name="nope"), GAConfig(), None, np.random.default_rng(0))
    with pytest.raises(TypeError, match="needs a CoevConfig"):
        CooperativeCoevolution(DecentralizedConfig(), GAConfig(), None, np.random.default_rng(0))


@pytest.mark.parametrize("ablate", [-1, 6, 2.5, True, "2"])
def test_an_invalid_ablated_leg_is_rejected(ablate):
    with pytest.raises(ValueError, match="is not a leg; allowed: none or 0-5"):
        build(DecentralizedConfig(), ablate=ablate)


def test_a_user_strategy_registers_with_one_class():
    @dataclass
    class ConstantConfig(StrategyConfig):
        name: str = "constant_test"

    class Constant(Strategy):
        name: ClassVar[str] = "constant_test"
        config_type: ClassVar[type] = ConstantConfig

        @property
        def evaluations_per_generation(self) -> int:
            return 2

        def _propose(self) -> Batch:
            return Batch(np.stack([mantis().standing_genome()] * 2), [-1, -1], self.generation)

        def _update(self, batch, fitness) -> None:
            self.generation += 1

    try:
        register_strategy(Constant)
        strategy = make_strategy(ConstantConfig(), GAConfig(), None, np.random.default_rng(0))
        run(strategy, 3)
        assert strategy.generation == 3
        with pytest.raises(ValueError, match="already taken"):
            register_strategy(type("Other", (Constant,), {}))
    finally:
        STRATEGIES.pop("constant_test", None)


# --- evaluations and batches -----------------------------------------------------------------


@all_configs
@pytest.mark.parametrize("ablate", [None, 4])
def test_evaluations_per_generation_are_what_one_generation_asks(config, ablate):
    strategy = build(config, ablate=ablate)
    is_coev = isinstance(strategy, CooperativeCoevolution)
    n_active = 6 if ablate is None else 5
    assert strategy.evaluations_per_generation == (50 * n_active if is_coev else 50)
    batches = run(strategy, tells_per_generation(strategy))
    assert sum(len(batch) for batch in batches) == strategy.evaluations_per_generation
    assert strategy.generation == 1
    assert all(batch.generation == 0 for batch in batches)
    assert strategy.ask().generation == 1


@all_configs
def test_ask_is_idempotent_until_tell(config):
    strategy = build(config)
    run(strategy, 1)
    first = strategy.ask()
    state = strategy.rng.bit_generator.state
    second = strategy.ask()
    assert second is first
    assert strategy.rng.bit_generator.state == state  # no further random draws
    assert not first.genomes.flags.writeable and not first.scored_leg.flags.writeable


@all_configs
def test_tell_checks_the_fitness_and_leaves_the_strategy_unchanged_on_error(config):
    strategy = build(config)
    with pytest.raises(RuntimeError, match="without a pending ask"):
        strategy.tell(np.ones(50))
    batch = strategy.ask()
    before = pickle.dumps(strategy.state())
    for bad in (np.ones(len(batch) - 1), np.ones((len(batch), 1)), -np.ones(len(batch))):
        with pytest.raises(ValueError, match="fitness must"):
            strategy.tell(bad)
    nan = np.ones(len(batch))
    nan[3] = np.nan
    with pytest.raises(ValueError, match=r"finite; non-finite values at indices \[3\]"):
        strategy.tell(nan)
    assert pickle.dumps(strategy.state()) == before
    strategy.tell(np.ones(len(batch)))  # the batch was still pending
    assert strategy.ask() is not batch


# --- disabled leg ----------------------------------------------------------------------------


@all_configs
@pytest.mark.parametrize("ablate", [0, 3, 5])
def test_a_disabled_leg_stands_in_every_asked_genome(config, ablate):
    strategy = build(config, ablate=ablate, seed=ablate)
    standing = mantis().standing_genome()[ablate]
    batches = run(strategy, 4 * tells_per_generation(strategy))
    for batch in batches:
        assert np.all(batch.genomes[:, ablate] == standing)
        assert ablate not in batch.scored_leg
    # ... while the other legs do evolve.
    assert not np.array_equal(batches[0].genomes[:, ablate - 1], batches[-1].genomes[:, ablate - 1])


@pytest.mark.parametrize("ablate", [None, 2])
def test_coev_asks_every_active_leg_in_order_with_the_others_as_collaborators(ablate):
    strategy = build(CoevConfig(), ablate=ablate)
    batch = strategy.ask()
    legs = [leg for leg in range(6) if leg != ablate]
    assert len(batch) == 50 * len(legs)
    assert np.array_equal(batch.scored_leg, np.repeat(legs, 50))
    for leg in legs:
        block = batch.genomes[batch.scored_leg == leg]
        assert np.array_equal(block[:, leg], strategy.populations[leg])
        others = [other for other in range(6) if other != leg]
        assert np.all(block[:, others] == strategy.collaborators[others])
    # The first collaborators are members of their populations.
    for leg in legs:
        assert np.any(np.all(strategy.populations[leg] == strategy.collaborators[leg], axis=(1, 2)))


def test_coev_previous_flies_with_the_best_of_the_previous_generation():
    strategy = build(CoevConfig(collaborators=Collaborators.previous))
    target = hidden_target()
    batch = strategy.ask()
    fitness = stand_in_fitness(batch.genomes, target, range(6))
    strategy.tell(fitness)
    following = strategy.ask()
    for leg in range(6):
        mine = batch.scored_leg == leg
        best = batch.genomes[mine][np.argmax(fitness[mine]), leg]
        assert np.all(following.genomes[following.scored_leg != leg][:, leg] == best)


def test_coev_current_updates_a_legs_collaborator_as_soon_as_its_pass_is_done():
    strategy = build(CoevConfig(collaborators=Collaborators.current), ablate=1)
    target = hidden_target()
    legs = [0, 2, 3, 4, 5]
    for step, leg in enumerate(legs):
        batch = strategy.ask()
        assert np.all(batch.scored_leg == leg) and len(batch) == 50
        assert strategy.generation == 0
        fitness = stand_in_fitness(batch.genomes, target, legs)
        strategy.tell(fitness)
        best = batch.genomes[np.argmax(fitness), leg]
        if step + 1 < len(legs):
            assert np.all(strategy.ask().genomes[:, leg] == best)
    assert strategy.generation == 1
    assert np.all(strategy.ask().scored_leg == 0)


def sorted_rows(chromosomes: np.ndarray) -> np.ndarray:
    """(n, 3, 3) chromosomes as (n, 9) rows in lexicographic order: a multiset to compare."""
    rows = chromosomes.reshape(len(chromosomes), -1)
    return rows[np.lexsort(rows.T[::-1])]


def test_decentralized_shuffle_flies_each_individual_exactly_once_per_generation():
    strategy = build(DecentralizedConfig(pairing=Pairing.shuffle))
    first = strategy.ask()
    orders = []
    for generation in range(4):
        batch = strategy.ask()
        for leg in range(6):
            flown = batch.genomes[:, leg]  # (50, 3, 3)
            population = strategy.populations[leg]
            # The flown chromosomes are the population, each individual exactly once ...
            assert np.array_equal(sorted_rows(flown), sorted_rows(population))
            # ... in a shuffled order, not the population's.
            assert not np.array_equal(flown, population)
            if generation == 0:  # the random initial population has no duplicates
                match = np.all(flown[:, None] == population[None], axis=(-2, -1))
                orders.append(np.argmax(match, axis=1))
        run(strategy, 1)
    assert len({tuple(order) for order in orders}) == 6  # one permutation per leg
    assert batch is not first


@pytest.mark.parametrize("pairing", list(Pairing))
def test_decentralized_credits_every_leg_with_its_gaits_fitness(pairing):
    strategy = build(DecentralizedConfig(pairing=pairing))
    batch = strategy.ask()
    fitness = stand_in_fitness(batch.genomes, hidden_target(), range(6))
    strategy.tell(fitness)
    top = np.argsort(-fitness, kind="stable")[:25]
    # Each leg's elites are exactly the chromosomes that flew in the 25 best gaits, best first.
    for leg in range(6):
        assert np.array_equal(strategy.populations[leg][:25], batch.genomes[top, leg])


def test_decentralized_rank_pairing_keeps_the_elite_gaits_intact():
    strategy = build(DecentralizedConfig(pairing=Pairing.rank))
    batch = run(strategy, 1)[0]
    fitness = stand_in_fitness(batch.genomes, hidden_target(), range(6))
    top = np.argsort(-fitness, kind="stable")[:25]
    assert np.array_equal(strategy.ask().genomes[:25], batch.genomes[top])


def test_centralized_keeps_the_elite_gaits_and_asks_the_population():
    strategy = build(CentralizedConfig())
    batch = run(strategy, 1)[0]
    fitness = stand_in_fitness(batch.genomes, hidden_target(), range(6))
    top = np.argsort(-fitness, kind="stable")[:25]
    following = strategy.ask()
    assert np.array_equal(following.genomes, strategy.population)
    assert np.array_equal(following.genomes[:25], batch.genomes[top])
    assert np.all(following.scored_leg == -1)


# --- seeds and state -------------------------------------------------------------------------


@all_configs
def test_the_same_seed_asks_the_same_gaits_and_another_seed_others(config):
    a = [batch.genomes for batch in run(build(config, seed=7), 4)]
    b = [batch.genomes for batch in run(build(config, seed=7), 4)]
    c = [batch.genomes for batch in run(build(config, seed=8), 4)]
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not any(np.array_equal(x, y) for x, y in zip(a, c, strict=True))


@all_configs
@pytest.mark.parametrize("ablate", [None, 2])
@pytest.mark.parametrize("pending", [False, True], ids=["between", "pending"])
@pytest.mark.parametrize("roundtrip", ["pickle", "deepcopy"])
def test_a_restored_strategy_continues_bit_identically(config, ablate, pending, roundtrip):
    target = hidden_target()
    original = build(config, ablate=ablate, seed=11)
    run(original, 3, target)  # mid-run: for coev-current, mid-generation too
    if pending:
        original.ask()
    state = original.state()
    saved = pickle.dumps(state)
    state = pickle.loads(saved) if roundtrip == "pickle" else copy.deepcopy(state)

    resumed = build(config, ablate=ablate, seed=999)  # another seed: restore must override it
    resumed.restore(state)
    assert resumed.generation == original.generation
    for _ in range(5):
        expected, got = original.ask(), resumed.ask()
        assert np.array_equal(got.genomes, expected.genomes)
        assert np.array_equal(got.scored_leg, expected.scored_leg)
        assert got.generation == expected.generation
        fitness = stand_in_fitness(expected.genomes, target, original.active_legs)
        original.tell(fitness)
        resumed.tell(fitness)
    # state() was a snapshot: the steps since did not change it.
    assert pickle.dumps(state) == saved


@pytest.mark.parametrize(
    ("saved", "restoring", "match"),
    [
        (CONFIGS["decentralized-shuffle"], CONFIGS["coev-previous"], "strategy='decentralized'"),
        (CONFIGS["coev-previous"], CONFIGS["coev-current"], "config.collaborators='previous'"),
        (CONFIGS["decentralized-rank"], CONFIGS["decentralized-shuffle"], "pairing='rank'"),
    ],
)
def test_restore_rejects_a_state_of_other_settings(saved, restoring, match):
    state = build(saved).state()
    with pytest.raises(ValueError, match=match):
        build(restoring).restore(state)
    with pytest.raises(ValueError, match="ablate=None"):
        build(saved, ablate=1).restore(state)


# --- the GA improves -------------------------------------------------------------------------


def best_fitness_per_batch(strategy: Strategy, target: np.ndarray, budget: int) -> list[float]:
    """Runs ``budget`` evaluations of the stand-in fitness; the best fitness of each batch."""
    evaluations, best = 0, []
    while evaluations < budget:
        batch = strategy.ask()
        fitness = stand_in_fitness(batch.genomes, target, strategy.active_legs)
        best.append(float(fitness.max()))
        strategy.tell(fitness)
        evaluations += len(batch)
    return best


@all_configs
def test_each_strategy_raises_its_best_fitness_well_above_the_initial_populations(config):
    # 600 evaluations: 12 generations of decentralized and centralized, 2 of coev.
    best = best_fitness_per_batch(build(config, seed=3), hidden_target(seed=2024), 600)
    initial, final = best[0], best[-1]
    assert initial < 0.1
    assert final > 3 * initial
    assert final > 0.15


@pytest.mark.parametrize("config", [CONFIGS["decentralized-shuffle"], CONFIGS["coev-previous"]])
def test_the_ga_improves_with_a_disabled_leg_too(config):
    best = best_fitness_per_batch(build(config, ablate=0, seed=4), hidden_target(seed=2025), 600)
    assert best[-1] > 3 * best[0]
