"""Evolution strategies behind one ask/tell interface, and the registry the run loop picks from.

Built in, by ``name`` (the ``name`` of the strategy's config in ``hexapod_ga.config``):

- ``decentralized`` (:class:`DecentralizedGA`): the paper's method, one GA per leg.
- ``coev`` (:class:`CooperativeCoevolution`): cooperative coevolution, the paper's baseline.
- ``centralized`` (:class:`CentralizedGA`): one GA over whole gaits.

``make_strategy(config, ga, ablate, rng)`` builds the one named by ``config.name``.

Adding a strategy takes one class and one registration::

    from dataclasses import dataclass
    from typing import ClassVar

    import numpy as np

    from hexapod_ga.config import StrategyConfig
    from hexapod_ga.operators import random_chromosomes
    from hexapod_ga.strategies import Batch, Strategy, register_strategy


    @dataclass
    class RandomSearchConfig(StrategyConfig):
        name: str = "random_search"


    @register_strategy
    class RandomSearch(Strategy):
        name: ClassVar[str] = "random_search"
        config_type: ClassVar[type] = RandomSearchConfig
        state_attributes: ClassVar[tuple[str, ...]] = ()  # everything that changes in a run

        @property
        def evaluations_per_generation(self) -> int:
            return self.population_size

        def _propose(self) -> Batch:  # may use self.rng; must not simulate
            genomes = random_chromosomes((self.population_size, 6), self.ga.init, self.rng)
            return Batch(genomes, np.full(len(genomes), -1), self.generation)

        def _update(self, batch: Batch, fitness: np.ndarray) -> None:
            self.generation += 1

A disabled leg (``self.ablate``) must keep ``standing_chromosome(leg)`` in every asked genome.
To select the new strategy from the command line, also store its config in Hydra's
``ConfigStore`` under the ``strategy`` group (see ``hexapod_ga.config``).
"""

from __future__ import annotations

import numpy as np

from hexapod_ga.config import GAConfig, StrategyConfig
from hexapod_ga.strategies.base import Batch, Strategy, check_ablate, standing_chromosome
from hexapod_ga.strategies.centralized import CentralizedGA
from hexapod_ga.strategies.coev import CooperativeCoevolution
from hexapod_ga.strategies.decentralized import DecentralizedGA

__all__ = [
    "STRATEGIES",
    "Batch",
    "CentralizedGA",
    "CooperativeCoevolution",
    "DecentralizedGA",
    "Strategy",
    "check_ablate",
    "make_strategy",
    "register_strategy",
    "standing_chromosome",
]

STRATEGIES: dict[str, type[Strategy]] = {}
"""Strategy classes by name; add one with :func:`register_strategy`."""


def register_strategy(cls: type[Strategy]) -> type[Strategy]:
    """Adds a :class:`Strategy` subclass to :data:`STRATEGIES` under ``cls.name``.

    Usable as a class decorator. Registering the same class twice is harmless.

    Raises:
        TypeError: if ``cls`` is not a Strategy subclass with a string ``name``.
        ValueError: if another class is already registered under that name.
    """
    if not (isinstance(cls, type) and issubclass(cls, Strategy)):
        raise TypeError(f"only Strategy subclasses can be registered; got {cls!r}")
    name = getattr(cls, "name", None)
    if not isinstance(name, str) or not name:
        raise TypeError(f"{cls.__name__} needs a class attribute `name: ClassVar[str]`")
    registered = STRATEGIES.get(name)
    if registered is not None and registered is not cls:
        raise ValueError(
            f"strategy name {name!r} is already taken by {registered.__module__}."
            f"{registered.__qualname__}"
        )
    STRATEGIES[name] = cls
    return cls


for _builtin in (DecentralizedGA, CooperativeCoevolution, CentralizedGA):
    register_strategy(_builtin)


def make_strategy(
    config: StrategyConfig,
    ga: GAConfig,
    ablate: int | None,
    rng: np.random.Generator,
) -> Strategy:
    """Builds the strategy named by ``config.name``.

    Args:
        config: the strategy's config dataclass (e.g. ``DecentralizedConfig``).
        ga: the GA settings.
        ablate: the disabled leg (0-5), or None for none.
        rng: the generator the strategy will own.

    Raises:
        ValueError: if no strategy of that name is registered.
    """
    try:
        cls = STRATEGIES[config.name]
    except KeyError:
        known = ", ".join(sorted(STRATEGIES))
        raise ValueError(f"unknown strategy {config.name!r}; known: {known}") from None
    return cls(config, ga, ablate, rng)
