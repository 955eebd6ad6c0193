"""Evolution strategies behind one ask/tell interface, and the registry everything reads.

Every module of this folder but ``strategy`` (the interface) holds one strategy: its config
dataclass (whose ``name`` is the strategy's name) and its class, declared once by its class
keywords, which register it. Importing this package imports them all, so :data:`STRATEGIES`
knows every strategy in the folder, in report order: the run loop, the Hydra ConfigStore
(``hexapod_ga.evolve.compose``), the sweep's allowed names and wildcards and the report's labels,
colours and compared set read it.

Built in: ``decentralized`` (:class:`DecentralizedGA`, the paper's method, one GA per leg),
``coev`` (:class:`CooperativeCoevolution`, the paper's baseline), ``centralized``
(:class:`CentralizedGA`, one GA over whole gaits), ``cmaes`` (:class:`CMAES`).

Adding a strategy takes one module here and one file ``conf/strategy/<name>.yaml``::

    from dataclasses import dataclass

    import numpy as np

    from hexapod_ga.config.settings import StrategyConfig
    from hexapod_ga.evolve.operators import random_chromosomes
    from hexapod_ga.evolve.strategies.strategy import Batch, Strategy


    @dataclass
    class RandomSearchConfig(StrategyConfig):
        name: str = "random_search"


    class RandomSearch(Strategy, config=RandomSearchConfig, order=4, colour="#ca9161"):
        # state=(...): the attributes that change in a run, for the checkpoint; none here

        def _propose(self) -> Batch:  # may use self.rng; must not simulate
            genomes = random_chromosomes((self.population_size, self.legs), self.ga.init, self.rng)
            return Batch(genomes, np.full(len(genomes), -1), self.generation)

        def _update(self, batch: Batch, fitness: np.ndarray) -> None:
            self.generation += 1

with ``conf/strategy/random_search.yaml`` holding ``defaults: [random_search_schema, _self_]``.
The robot has ``self.legs`` legs (``self.mantis``); a disabled leg (``self.ablate``) must keep
``self.standing_chromosome(leg)`` in every asked genome. A strategy whose generation is not
``ga.population_size`` gaits says so in the class method ``generation_size``.
"""

from __future__ import annotations

import importlib
import pkgutil

import numpy as np

from hexapod_ga.config.robot import SIX_LEGS
from hexapod_ga.config.settings import GAConfig, StrategyConfig
from hexapod_ga.evolve.strategies.strategy import (
    STRATEGIES,
    Batch,
    Strategy,
    register_strategy,
    standing_chromosome,
)

__all__ = [
    "STRATEGIES",
    "Batch",
    "Strategy",
    "make_strategy",
    "register_strategy",
    "standing_chromosome",
    "strategy_names",
]

for _module in pkgutil.iter_modules(__path__):
    if _module.name != "strategy":
        importlib.import_module(f"{__name__}.{_module.name}")
# the registry in the report's order, whatever order the modules were found in
_ordered = sorted(STRATEGIES.items(), key=lambda item: (item[1].report_order, item[0]))
STRATEGIES.clear()
STRATEGIES.update(_ordered)


def strategy_names() -> tuple[str, ...]:
    """Every strategy's name, in the report's order."""
    return tuple(STRATEGIES)


def make_strategy(
    config: StrategyConfig,
    ga: GAConfig,
    ablate: int | None,
    rng: np.random.Generator,
    legs: int = SIX_LEGS,
) -> Strategy:
    """Builds the strategy named by ``config.name``.

    Args:
        config: the strategy's config dataclass (e.g. ``DecentralizedConfig``).
        ga: the GA settings.
        ablate: the disabled leg (0 to ``legs`` - 1), or None for none.
        rng: the generator the strategy will own.
        legs: the robot's leg count (``robot.legs``: 4, 6 or 8).

    Raises:
        ValueError: if no strategy of that name is registered.
    """
    try:
        cls = STRATEGIES[config.name]
    except KeyError:
        known = ", ".join(STRATEGIES)
        raise ValueError(f"unknown strategy {config.name!r}; known: {known}") from None
    return cls(config, ga, ablate, rng, legs)
