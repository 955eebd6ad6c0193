"""Cooperative coevolution: each leg's individuals are flown with the other legs' collaborators.

One population of leg chromosomes per leg, N in all (a disabled leg's is skipped entirely). Every
individual of an active leg is flown in a gait whose other legs are the current collaborators, one
chromosome per leg; the individual's fitness is that gait's fitness. A generation therefore
simulates ``population_size`` gaits per active leg: N x 50 (300 on six legs, or 250 with a
disabled leg).

Collaborators (``CoevConfig.collaborators``):

- ``previous`` [paper] "the highest-performing individuals from the previous generation": one
  batch per generation holds all the gaits of every active leg (legs in order 0 to N-1); after
  ``tell()`` each leg's collaborator becomes the best individual of its pass and every leg
  reproduces.
- ``current`` [authors] legs in turn: one batch per active leg; after ``tell()`` for a leg, its
  collaborator becomes the best of its pass at once (the next leg already flies with it) and the
  leg reproduces. ``generation`` increments after the last active leg.

The first collaborators are one random member of each population.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from hexapod_ga.config.settings import GAConfig, StrategyConfig
from hexapod_ga.evolve.operators import next_generation, random_chromosomes
from hexapod_ga.evolve.strategies.strategy import (
    Batch,
    Strategy,
)


class Collaborators(StrEnum):
    previous = "previous"  # [paper] the best of the previous generation
    current = "current"  # [authors] a leg's best is updated as soon as its pass is done


@dataclass
class CoevConfig(StrategyConfig):
    name: str = "coev"
    collaborators: Collaborators = Collaborators.previous


class CooperativeCoevolution(
    Strategy,
    config=CoevConfig,
    order=1,
    colour="#de8f05",  # seaborn's colour-blind palette
    state=("populations", "collaborators", "_leg_cursor"),
):
    """Cooperative coevolution of N leg populations.

    Attributes:
        populations: ``(N, n, 3, 3)`` leg chromosomes; a disabled leg's population holds its
            standing chromosome and never evolves.
        collaborators: ``(N, 3, 3)`` the chromosome each leg contributes to the other legs'
            gaits; a disabled leg's is its standing chromosome.
    """

    def _start(self) -> None:
        config, ga, rng = self.config, self.ga, self.rng
        self.collaborator_mode = Collaborators(config.collaborators)
        n = self.population_size
        self.populations = random_chromosomes((self.legs, n), ga.init, rng)
        first = rng.integers(0, n, size=self.legs)
        self.collaborators = self.populations[np.arange(self.legs), first]
        if self.ablate is not None:
            self.populations[self.ablate] = self.standing_chromosome(self.ablate)
            self.collaborators[self.ablate] = self.standing_chromosome(self.ablate)
        # Index into active_legs of the leg flown next (``current`` mode only).
        self._leg_cursor = 0

    @classmethod
    def generation_size(cls, ga: GAConfig, legs: int, ablate: int | None) -> int:
        """Every working leg's individuals, each flown once: ``population_size`` x legs."""
        return int(ga.population_size) * (legs - (ablate is not None))

    def _legs_to_fly(self) -> tuple[int, ...]:
        if self.collaborator_mode is Collaborators.previous:
            return self.active_legs
        return (self.active_legs[self._leg_cursor],)

    def _propose(self) -> Batch:
        n = self.population_size
        legs = self._legs_to_fly()
        genomes = np.broadcast_to(self.collaborators, (len(legs), n, *self.collaborators.shape))
        genomes = genomes.copy()  # (legs, n, N, 3, 3)
        for block, leg in enumerate(legs):
            genomes[block, :, leg] = self.populations[leg]
        return Batch(
            genomes=genomes.reshape(len(legs) * n, *self.collaborators.shape),
            scored_leg=np.repeat(legs, n),
            generation=self.generation,
        )

    def _update(self, batch: Batch, fitness: np.ndarray) -> None:
        legs = self._legs_to_fly()
        leg_fitness = fitness.reshape(len(legs), self.population_size)
        populations = self.populations.copy()
        collaborators = self.collaborators.copy()
        for block, leg in enumerate(legs):
            collaborators[leg] = self.populations[leg, np.argmax(leg_fitness[block])]
            populations[leg] = next_generation(
                self.populations[leg], leg_fitness[block], self.ga, self.rng
            ).population
        self.populations = populations
        self.collaborators = collaborators
        if self.collaborator_mode is Collaborators.previous:
            self.generation += 1
        else:
            self._leg_cursor += 1
            if self._leg_cursor == len(self.active_legs):
                self._leg_cursor = 0
                self.generation += 1
