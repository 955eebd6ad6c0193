"""The centralized baseline: one GA over whole gaits.

One population of ``population_size`` whole genomes ``(N, 3, 3)``, roulette selection on the gait's
fitness and the same operators as the leg GAs, applied per leg chromosome: the uniform crossover
mask has one entry per joint (3N per gait, 18 on six legs) and single-point mutation hits each leg
chromosome once. A disabled leg keeps its standing chromosome and is left out of the operators. The
paper names this baseline but reports no result for it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hexapod_ga.config.settings import StrategyConfig
from hexapod_ga.evolve.operators import next_generation, random_chromosomes
from hexapod_ga.evolve.strategies.strategy import (
    Batch,
    Strategy,
)


@dataclass
class CentralizedConfig(StrategyConfig):
    name: str = "centralized"


class CentralizedGA(
    Strategy,
    config=CentralizedConfig,
    order=2,
    colour="#029e73",  # seaborn's colour-blind palette
    state=("population",),
):
    """A single GA over whole gaits, ``population_size`` gaits per generation.

    Attributes:
        population: ``(n, N, 3, 3)`` genomes, asked in this order (elites first after the first
            generation).
    """

    def _start(self) -> None:
        ga, rng = self.ga, self.rng
        self.population = random_chromosomes((self.population_size, self.legs), ga.init, rng)
        if self.ablate is not None:
            self.population[:, self.ablate] = self.standing_chromosome(self.ablate)

    def _propose(self) -> Batch:
        return Batch(
            genomes=self.population,
            scored_leg=np.full(self.population_size, -1),
            generation=self.generation,
        )

    def _update(self, batch: Batch, fitness: np.ndarray) -> None:
        legs = list(self.active_legs)
        population = self.population.copy()
        population[:, legs] = next_generation(
            self.population[:, legs], fitness, self.ga, self.rng
        ).population
        self.population = population
        self.generation += 1
