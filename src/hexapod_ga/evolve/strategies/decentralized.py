"""Decentralized evolution (the paper's method): one GA per leg, credited with the gait's fitness.

One population of leg chromosomes per leg (N in all) evolves on its own. Each generation forms
``population_size`` gaits by taking one individual from every leg's population; every leg's
individual in a gait receives that gait's fitness, and each active leg's population then
reproduces with :func:`hexapod_ga.evolve.operators.next_generation`. No leg sees another leg's
chromosome.

Pairing of the individuals into gaits (``DecentralizedConfig.pairing``):

- ``shuffle`` [paper] "formed by sampling one individual from each leg's population": a fresh
  random permutation per leg per generation, so each individual flies exactly once.
- ``rank`` [authors] gait i is made of the i-th individual of every population. Because
  ``next_generation`` puts the elites first in fitness order and every leg's individual in a gait
  has the same fitness, the elite gaits survive intact as gaits.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from hexapod_ga.config.settings import StrategyConfig
from hexapod_ga.evolve.operators import next_generation, random_chromosomes
from hexapod_ga.evolve.strategies.strategy import (
    Batch,
    Strategy,
)


class Pairing(StrEnum):
    shuffle = "shuffle"  # [paper] "sampling one individual from each leg's population"
    rank = "rank"  # [authors] gait i = the i-th best of every leg's population


@dataclass
class DecentralizedConfig(StrategyConfig):
    name: str = "decentralized"
    pairing: Pairing = Pairing.shuffle


class DecentralizedGA(
    Strategy,
    config=DecentralizedConfig,
    order=0,
    colour="#0173b2",  # seaborn's colour-blind palette
    state=("populations", "_pairing"),
):
    """N independent leg GAs evaluated together, ``population_size`` gaits per generation.

    Attributes:
        populations: ``(N, n, 3, 3)`` leg chromosomes; a disabled leg's population holds its
            standing chromosome and never evolves.
    """

    def _start(self) -> None:
        config, ga, rng = self.config, self.ga, self.rng
        self.pairing = Pairing(config.pairing)
        # Drawn for all legs, so the active legs start alike with and without an ablation.
        self.populations = random_chromosomes((self.legs, self.population_size), ga.init, rng)
        if self.ablate is not None:
            self.populations[self.ablate] = self.standing_chromosome(self.ablate)
        # (N, n) int: gait g of the pending batch is made of individual _pairing[leg, g] of
        # every leg; None when no batch is pending.
        self._pairing: np.ndarray | None = None

    def _propose(self) -> Batch:
        n = self.population_size
        identity = np.tile(np.arange(n), (self.legs, 1))
        if self.pairing is Pairing.shuffle:
            pairing = self.rng.permuted(identity, axis=1)
        else:
            pairing = identity
        self._pairing = pairing
        genomes = self.populations[np.arange(self.legs)[:, None], pairing]  # (N, n, 3, 3)
        return Batch(
            genomes=genomes.transpose(1, 0, 2, 3),
            scored_leg=np.full(n, -1),
            generation=self.generation,
        )

    def _update(self, batch: Batch, fitness: np.ndarray) -> None:
        pairing = self._pairing
        assert pairing is not None  # set by _propose with the pending batch
        leg_fitness = np.empty(pairing.shape)  # (N, n), per individual of each leg
        leg_fitness[np.arange(self.legs)[:, None], pairing] = fitness[None, :]
        populations = self.populations.copy()
        for leg in self.active_legs:
            populations[leg] = next_generation(
                self.populations[leg], leg_fitness[leg], self.ga, self.rng
            ).population
        self.populations = populations
        self._pairing = None
        self.generation += 1
