"""How many generations each strategy has had after a number of evaluations.

Early comparisons are between strategies whose generations differ in size: after 350 evaluations
coevolution (a generation of 50 gaits per active leg: 300 with six) has finished one generation
and decentralized evolution (50 gaits) seven. The findings print each strategy's generations
beside the evaluations. The size of a generation is the strategy's own
(``Strategy.generation_size``) for the population the summary's ``meta.json`` records; a summary
that records none (the first study's, made before ``meta.json`` held its settings) was made with
the default population, and gets it.
"""

from __future__ import annotations

from hexapod_ga.config.settings import GAConfig, parse_ablate
from hexapod_ga.evolve.strategies import STRATEGIES
from hexapod_ga.report import labels


def evaluations_per_generation(meta: dict, strategy: str, ablate: str) -> int:
    """Gaits one generation of ``strategy`` simulates under condition ``ablate`` in the runs
    of ``meta`` (its class's ``generation_size``)."""
    population = meta.get("settings", {}).get("ga", {}).get("population_size")
    ga = GAConfig(population_size=int(population or GAConfig().population_size))
    legs = int(labels.legs_of(meta))
    return int(STRATEGIES[strategy].generation_size(ga, legs, parse_ablate(ablate)))


def generations_text(meta: dict, ablate: str, evaluations: int) -> str:
    """Each strategy's whole generations after ``evaluations``, in ``meta``'s order of
    strategies: ``7 / 1 / 7``."""
    return " / ".join(
        str(evaluations // evaluations_per_generation(meta, strategy, ablate))
        for strategy in meta["strategies"]
    )
