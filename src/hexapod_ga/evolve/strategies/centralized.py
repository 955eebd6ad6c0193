"""The centralized baseline: one GA over whole gaits.

One population of ``population_size`` whole genomes ``(N, 3, 3)``, roulette selection on the gait's
fitness and the same operators as the leg GAs, applied per leg chromosome: the uniform crossover
mask has one entry per joint (3N per gait, 18 on six legs) and single-point mutation hits each leg
chromosome once. A disabled leg keeps its standing chromosome and is left out of the operators. The
paper names this baseline but reports no result for it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from hexapod_ga.config.robot import SIX_LEGS
from hexapod_ga.config.settings import GAConfig, StrategyConfig
from hexapod_ga.evolve.operators import next_generation, random_chromosomes
from hexapod_ga.evolve.strategies.strategy import (
    Batch,
    Strategy,
    register_strategy,
)


@dataclass
class CentralizedConfig(StrategyConfig):
    name: str = "centralized"


@register_strategy
class CentralizedGA(Strategy):
    """A single GA over whole gaits, ``population_size`` gaits per generation.

    Attributes:
        population: ``(n, N, 3, 3)`` genomes, asked in this order (elites first after the first
            generation).
    """

    name: ClassVar[str] = "centralized"
    report_order: ClassVar[int] = 2
    colour: ClassVar[str] = "#029e73"  # seaborn's colour-blind palette
    config_type: ClassVar[type] = CentralizedConfig
    state_attributes: ClassVar[tuple[str, ...]] = ("population",)

    def __init__(
        self,
        config: CentralizedConfig,
        ga: GAConfig,
        ablate: int | None,
        rng: np.random.Generator,
        legs: int = SIX_LEGS,
    ) -> None:
        super().__init__(config, ga, ablate, rng, legs)
        self.population = random_chromosomes((self.population_size, self.legs), ga.init, rng)
        if self.ablate is not None:
            self.population[:, self.ablate] = self.standing_chromosome(self.ablate)

    @property
    def evaluations_per_generation(self) -> int:
        return self.population_size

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
